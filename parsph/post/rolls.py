"""How long the channel's start-up rolls live: their amplitude over time.

    python -m parsph.post rolls DIR [--compare LABEL=DIR]

The channel's `perturbation` (cases/channel.py) adds streamwise rolls of amplitude A u_tau,
k = 2 pairs across the span, whose mean along x is

    w = -(A u_tau H / (2 Ly)) cos(4 pi y / Ly) sin^2(pi z / H),
    v =  (A u_tau / 8) sin(4 pi y / Ly) sin(2 pi z / H).

For every snapshot the fluid's w and v (rows with 0 < z < H) are projected on these shapes
(least squares: sum q g / sum g^2) and divided by the start's amplitudes: 1 at t = 0, and
in water that only the viscosities resist about exp(-(nu + nu_T) k^2 t), with
k^2 = (4 pi / Ly)^2 + (pi / H)^2 = 1.7e4 m^-2 for Ly = H = 0.1 m. The projection is tied to
the start's spanwise phase: rolls that drift across the span by a quarter of their
wavelength Ly / 2 project to nothing. So the same shapes are also fitted with a free phase
(cos and sin of 4 pi y / Ly together): that amplitude over the start's, and the drift of the
w pattern in wavelengths (0.5: the pattern turned over or moved by half a wavelength; the
signed projection tells which).
A pressure term whose error depends on the particles' arrangement makes the water resist
being turned over like an elastic solid: the rolls reverse within a third of a second
(docs/validation/channel.md, "What resists the rolls"). Written to DIR/rolls.csv (time,
w and v amplitudes over u_tau, over the start's) and drawn in DIR/rolls.png with the runs
of --compare.
"""

import cmath
import math
from pathlib import Path

import numpy as np

from ..io import load
from .channel import friction_velocity
from .panels import finish, row_of_panels

COLUMNS = ("time [s]", "w amplitude/u_tau [-]", "v amplitude/u_tau [-]",
           "w over start [-]", "v over start [-]", "w any phase over start [-]",
           "v any phase over start [-]", "w drift [wavelengths]")
PAIRS = 2  # roll pairs across the span, as cases/channel.py makes them


def shapes(y, z, ly, depth):
    """(w shape, v shape) of the rolls' x-mean at (y, z) (m): cos(4 pi y/Ly) sin^2(pi z/H),
    sin(4 pi y/Ly) sin(2 pi z/H)."""
    ay = 2.0 * math.pi * PAIRS / ly
    return (np.cos(ay * y) * np.sin(math.pi * z / depth) ** 2,
            np.sin(ay * y) * np.sin(2.0 * math.pi * z / depth))


def amplitudes(x, v, ly, depth):
    """(w, v) amplitudes (m/s) of the fluid rows at x with velocities v on the rolls' shapes."""
    inside = (x[:, 2] > 0.0) & (x[:, 2] < depth)
    gw, gv = shapes(x[inside, 1], x[inside, 2], ly, depth)
    return (float(np.sum(v[inside, 2] * gw) / np.sum(gw * gw)),
            float(np.sum(v[inside, 1] * gv) / np.sum(gv * gv)))


def free_phase(x, v, ly, depth, start_w, start_v):
    """(w, v) amplitudes over the start's (start_w, start_v, m/s) of the fluid rows at x with
    velocities v on the rolls' shapes at any spanwise phase, and the w pattern's drift across
    the span (wavelengths Ly / PAIRS, in [-0.5, 0.5])."""
    inside = (x[:, 2] > 0.0) & (x[:, 2] < depth)
    y, z = x[inside, 1], x[inside, 2]
    gw, gv = shapes(y, z, ly, depth)
    # the same shapes a quarter wavelength further: rolls drifted by y0 are
    # cos(phi) g + sin(phi) q with phi = 2 pi PAIRS y0 / Ly
    qw, qv = shapes(y - ly / (4.0 * PAIRS), z, ly, depth)
    (wg, wq), *_ = np.linalg.lstsq(np.column_stack([gw, qw]), v[inside, 2], rcond=None)
    (vg, vq), *_ = np.linalg.lstsq(np.column_stack([gv, qv]), v[inside, 1], rcond=None)
    w_rel = complex(wg, wq) / start_w
    return abs(w_rel), abs(complex(vg, vq) / start_v), cmath.phase(w_rel) / (2.0 * math.pi)


def start_amplitudes(a, ly):
    """The start's (w, v) amplitudes (m/s) of rolls of amplitude a (m/s; the case's
    perturbation times u_tau) in a span of ly depths."""
    return -0.5 * a / ly, a / (4.0 * PAIRS)


def snapshot_row(path):
    """A row of COLUMNS for one snapshot of a channel run (nan ratios without rolls)."""
    d = load(path)
    case = d["attrs"]["parameters"]["case"]
    depth = case["depth"]
    u_tau = friction_velocity(case)
    fluid = d["kind"] == 0
    x, v, ly = d["position"][fluid], d["velocity"][fluid], case["ly"] * depth
    aw, av = amplitudes(x, v, ly, depth)
    row = (float(d["attrs"]["time"]), aw / u_tau, av / u_tau)
    a = case["perturbation"] * u_tau
    if a <= 0:
        return row + (math.nan,) * (len(COLUMNS) - len(row))
    start_w, start_v = start_amplitudes(a, case["ly"])
    return row + (aw / start_w, av / start_v) + free_phase(x, v, ly, depth, start_w, start_v)


def table(out_dir):
    """The rows of every snapshot in DIR/snapshots, written to DIR/rolls.csv, or where the
    snapshots are gone the rows of that file."""
    out_dir = Path(out_dir)
    paths = sorted((out_dir / "snapshots").glob("*.h5"))
    csv = out_dir / "rolls.csv"
    if paths:
        rows = [snapshot_row(p) for p in paths]
        with open(csv, "w") as f:
            f.write(",".join(COLUMNS) + "\n")
            f.writelines(",".join(repr(v) for v in r) + "\n" for r in rows)
        return rows
    if csv.exists():  # tables of session 17 have the first five columns only
        rows = [tuple(float(v) for v in line.split(","))
                for line in csv.read_text().splitlines()[1:]]
        return [r + (math.nan,) * (len(COLUMNS) - len(r)) for r in rows]
    raise FileNotFoundError(f"{out_dir}: no snapshots and no rolls.csv")


def figure(out_dir, runs=None, png=None):
    """DIR/rolls.png: the w and v amplitudes over the start's against time, DIR's and those
    of the runs in `runs` ({label: dir}); or to the file `png`."""
    out_dir = Path(out_dir)
    plt, fig, axes, dirs = row_of_panels(out_dir, runs, 2)
    for label, d, colour in dirs:
        rows = np.array(table(d))
        for ax, col in zip(axes, (3, 4)):
            ax.plot(rows[:, 0], rows[:, col], color=colour, label=label)
            ax.plot(rows[:, 0], rows[:, col + 2], color=colour, ls=":")
    for ax, name in zip(axes, ("w", "v")):
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.set_title(f"{name}: x-mean on the start's shape (dotted: any phase)", fontsize=10)
    return finish(plt, fig, axes, "amplitude / the start's", Path(png or out_dir / "rolls.png"))
