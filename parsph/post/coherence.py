"""How much of a channel's velocity fluctuation is resolved flow and how much particle noise.

    python -m parsph.post coherence DIR

A resolved eddy moves its neighbouring particles together; the noise of a disordered SPH
particle arrangement is uncorrelated from one particle to the next. For every snapshot of a
channel run, in three bands over the depth, the fluctuation q' of each velocity component
about its layer's mean profile (layers one spacing thick, a mean and a linear trend in z:
near the bed the mean velocity changes by half u_tau across a layer) is averaged over
patches of `patch` x `patch` spacings within a layer (N particles each, about patch^2). A
signal made of a part that is smooth over a patch (variance s_c^2) and white noise (s_n^2)
has

    var(q') = s_c^2 + s_n^2,        var(patch means) = s_c^2 + s_n^2 / N,

so the coherent fraction f = s_c^2 / var(q') = (R^2 - 1/N) / (1 - 1/N), R^2 the ratio of the
two variances: f = 1 for a flow resolved over the patch, 0 for white noise. Eddies smaller
than a patch count as noise (they are not resolved by 4 spacings anyway). The same with
covariances says how much of the resolved shear stress -u'w' the smooth part carries.
Written to DIR/coherence.csv: time, band (z/H), component (u, v, w, uw), rms / u_tau (for
uw: -u'w' / u_tau^2), f; drawn over time in DIR/coherence.png (with the runs of --compare).
"""

import math
from pathlib import Path

import numpy as np

from ..io import load
from .channel import friction_velocity
from .pair_stress import layer_index, layer_means
from .panels import finish, row_of_panels

BANDS = ((0.1, 0.35), (0.35, 0.6), (0.6, 0.85))  # z / H
COMPONENTS = ("u", "v", "w", "uw")
COLUMNS = ("time [s]", "z/H low [-]", "z/H high [-]", "component",
           "rms/u_tau or -u'w'/u_tau^2 [-]", "coherent fraction [-]")


def _fluctuation(x, q, dx):
    """q about its layers' mean profiles (a mean and a linear trend in z per layer), and the
    rows' layer numbers."""
    z = x[:, 2]

    def layer_mean(values):
        return layer_means(z, values, dx)

    dz = z - layer_mean(z)
    szz = layer_mean(dz * dz)
    # a layer of one height (a lattice) has no trend; its dz are round-off
    spread = szz > (1e-6 * dx) ** 2
    slope = np.where(spread, layer_mean(dz * q) / np.where(spread, szz, 1.0), 0.0)
    return q - layer_mean(q) - slope * dz, layer_index(z, dx)


def coherent_fraction(x, q, dx, patch, lx, ly, other=None):
    """(rms of q about its layers' mean profiles, coherent fraction f) of the rows at
    positions x (m) with values q; layers dx thick, patches patch x patch spacings of a
    layer, periodic lengths lx, ly (m) along x and y (the last patch of a row is shorter
    when patch dx does not divide them). With `other` (values of a second quantity): (the
    covariance of the two fluctuations, its coherent fraction), the same formula with
    covariances for variances."""
    fluct, layer = _fluctuation(x, q, dx)
    second = fluct if other is None else _fluctuation(x, other, dx)[0]
    cov = float(np.mean(fluct * second))
    scale = math.sqrt(float(np.mean(fluct ** 2)) * float(np.mean(second ** 2)))
    if scale <= 1e-24 * float(np.mean(q ** 2)) or abs(cov) <= 1e-12 * scale:
        # no fluctuation (a profile on a lattice: round-off only), or none correlated
        return 0.0, math.nan
    side = patch * dx
    ix = np.floor(np.mod(x[:, 0], lx) / side).astype(np.int64)
    iy = np.floor(np.mod(x[:, 1], ly) / side).astype(np.int64)
    nx, ny = int(ix.max()) + 1, int(iy.max()) + 1
    key = (layer * nx + ix) * ny + iy
    _, group, size = np.unique(key, return_inverse=True, return_counts=True)
    m1 = np.bincount(group, weights=fluct) / size
    m2 = np.bincount(group, weights=second) / size
    r2 = float(np.sum(size * m1 * m2) / np.sum(size)) / cov
    inv_n = float(np.mean(1.0 / size[group]))  # 1/N averaged over the rows
    f = (r2 - inv_n) / (1.0 - inv_n)
    return (math.sqrt(cov) if other is None else cov), f


def snapshot_rows(path, patch=4):
    """[row of COLUMNS] of a snapshot: every band and component."""
    d = load(path)
    case = d["attrs"]["parameters"]["case"]
    depth, dx = case["depth"], case["dx"]
    u_tau = friction_velocity(case)
    fluid = d["kind"] == 0
    x, v = d["position"][fluid], d["velocity"][fluid]
    rows = []
    for lo, hi in BANDS:
        band = (x[:, 2] >= lo * depth) & (x[:, 2] < hi * depth)
        periods = (case["lx"] * depth, case["ly"] * depth)
        for k, name in enumerate(COMPONENTS[:3]):
            rms, f = coherent_fraction(x[band], v[band, k], dx, patch, *periods)
            rows.append((float(d["attrs"]["time"]), lo, hi, name, rms / u_tau, f))
        cov, f = coherent_fraction(x[band], v[band, 0], dx, patch, *periods, other=v[band, 2])
        rows.append((float(d["attrs"]["time"]), lo, hi, "uw", -cov / u_tau ** 2, f))
    return rows


def csv_name(patch=4):
    """DIR/coherence.csv for the default patches of 4 spacings, coherence_pN.csv for N."""
    return "coherence.csv" if patch == 4 else f"coherence_p{patch}.csv"


def table(out_dir, since=0.0, patch=4, until=math.inf):
    """The rows of every snapshot in DIR/snapshots (patches of `patch` spacings), written to
    DIR/csv_name(patch), or where the snapshots are gone (the validation page's runs keep
    their tables) the rows of that file; returns those at since <= t <= until (s)."""
    out_dir = Path(out_dir)
    paths = sorted((out_dir / "snapshots").glob("*.h5"))
    csv = out_dir / csv_name(patch)
    if paths:
        rows = [r for path in paths for r in snapshot_rows(path, patch)]
        with open(csv, "w") as f:
            f.write(",".join(COLUMNS) + "\n")
            f.writelines(",".join(str(v) if isinstance(v, str) else repr(v) for v in r)
                         + "\n" for r in rows)
    elif csv.exists():
        rows = []
        for line in csv.read_text().splitlines()[1:]:
            t, lo, hi, name, rms, f = line.split(",")
            rows.append((float(t), float(lo), float(hi), name, float(rms), float(f)))
    else:
        raise FileNotFoundError(f"{out_dir}: no snapshots and no {csv.name}")
    return [r for r in rows if since - 1e-9 <= r[0] <= until + 1e-9]


def summary(rows):
    """{(band, component): (mean rms / u_tau, mean f)} over the rows' snapshots."""
    out = {}
    for lo, hi in BANDS:
        for name in COMPONENTS:
            sel = [r for r in rows if r[1] == lo and r[3] == name]
            if sel:
                out[f"{lo:g}-{hi:g}", name] = (float(np.mean([r[4] for r in sel])),
                                               float(np.nanmean([r[5] for r in sel])))
    return out


def figure(out_dir, runs=None, since=0.0, patch=4, until=math.inf, png=None):
    """DIR/coherence.png: per band, the rms of u' and w' over u_tau and their coherent
    parts (rms sqrt(f)) over time, of DIR and of every run in `runs` ({label: dir}, each
    with its snapshots or coherence.csv); or to the file `png`."""
    out_dir = Path(out_dir)
    plt, fig, axes, dirs = row_of_panels(out_dir, runs, len(BANDS))
    for label, d, colour in dirs:
        rows = table(d, since, patch, until)
        for ax, (lo, hi) in zip(axes, BANDS):
            for name, style in (("u", "-"), ("w", "--")):
                sel = [r for r in rows if r[1] == lo and r[3] == name]
                t = np.array([r[0] for r in sel])
                rms = np.array([r[4] for r in sel])
                part = rms * np.sqrt(np.clip([r[5] for r in sel], 0.0, 1.0))
                ax.plot(t, rms, style, color=colour, lw=0.8, label=f"{label}: {name}'")
                ax.plot(t, part, style, color=colour, lw=2.0,
                        label=f"{label}: {name}', coherent part")
    for ax, (lo, hi) in zip(axes, BANDS):
        ax.set_title(f"{lo:g} < z/H < {hi:g}")
    return finish(plt, fig, axes, "rms / u_tau", Path(png or out_dir / "coherence.png"))
