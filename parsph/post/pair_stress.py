"""What carries the channel's shear stress: the pair forces across horizontal planes.

    python -m parsph.post pair_stress DIR [--compare LABEL=DIR ...]

For every snapshot of a channel run (cases/channel.py) and the planes z = H/4, H/2, 3H/4,
the streamwise force per unit bed area (Pa) that the fluid below a plane exerts on the fluid
above it through the two pair terms of the momentum equation (momentum.py): the pressure
term -m_a m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab and the viscous term with nu + nu_T.
In a channel in equilibrium the total is -rho u_tau^2 (1 - z/H); in a Newtonian fluid the
pressure carries none of it (it is isotropic), so a pressure part is the discretisation's
own shear stress: on a disordered particle arrangement the symmetric SPH pressure gradient
has tangential pair forces whose sum does not vanish, at pressures (rho g H, about 1 kPa
here) a thousand times the bed stress (about 1 Pa). Written to DIR/pair_stress.csv with
the resolved shear -u'w' of the snapshot's layer about each plane for comparison, and drawn
over time in DIR/pair_stress.png (with the runs of --compare);
the snapshot's particles are used as stored (fluid rows only, periodic along x and y), the
pressure less the still water's where the run subtracts it (Physics.still_depth).

The pressure part is split (the term is linear in p) into that of the layer means of p (the
mean over the rows of each layer one spacing thick, a function of z only: what a shear
stress from the arrangement's anisotropy alone would be) and that of the fluctuations about
them, with the fluctuations' rms within 2h of the plane: in the turbulent channel the
fluctuations carry it (docs/validation/channel.md).

The last column says how much of nu du/dz the viscous term passes on across each plane on
the snapshot's own arrangement (`shear_factor`: a uniform shear imposed on its positions),
so that the viscous part can be read against (nu + nu_T) dU/dz of the mean profile.
"""

import math
from pathlib import Path

import numba as nb
import numpy as np

from ..io import load
from ..kernels import NAMES as KERNELS
from ..kernels import dw, sigma
from ..physics.momentum import pressure_factor, viscous_factor
from ..physics.still_water import still_pressure
from .panels import finish, row_of_panels

PLANES = (0.25, 0.5, 0.75)  # z / H


@nb.njit(cache=True)
def plane_forces(x, v, p, rho, m, nu, z0, lx, ly, h, kern, sig):
    """(pressure, viscous) x-force (N) on the rows above z0 from those below it: every pair
    of rows within 2h across the plane, x and y periodic with periods lx, ly (m)."""
    fp = 0.0
    fv = 0.0
    n = x.shape[0]
    r2max = 4.0 * h * h
    eta2 = 0.01 * h * h
    for a in range(n):
        if x[a, 2] <= z0 or x[a, 2] > z0 + 2.0 * h:
            continue
        for b in range(n):
            if x[b, 2] > z0 or x[b, 2] < z0 - 2.0 * h:
                continue
            rx = x[a, 0] - x[b, 0]
            rx -= lx * round(rx / lx)
            ry = x[a, 1] - x[b, 1]
            ry -= ly * round(ry / ly)
            rz = x[a, 2] - x[b, 2]
            r2 = rx * rx + ry * ry + rz * rz
            if r2 >= r2max or r2 == 0.0:
                continue
            r = math.sqrt(r2)
            dw_r = dw(r, h, kern, sig) / r
            fp += m[a] * pressure_factor(m[b], p[a] / rho[a] ** 2, p[b] / rho[b] ** 2, dw_r) * rx
            udotr = ((v[a, 0] - v[b, 0]) * rx + (v[a, 1] - v[b, 1]) * ry
                     + (v[a, 2] - v[b, 2]) * rz)
            fv += m[a] * viscous_factor(m[b], 10.0, nu[a], nu[b], rho[a], rho[b], udotr, r2,
                                        eta2, dw_r) * rx
    return fp, fv


def shear_factor(x, rho, m, z0, lx, ly, h, kern, sig, rho0):
    """The viscous pair term's shear stress across z0 on the arrangement x under the uniform
    shear u = z (1/s) with nu = 1 m^2/s, over the exact rho0 nu du/dz: 1 where the
    discrete sums are the integrals; 0.86 on the cubic lattice at h = 1.3 dx (Wendland),
    whose fourth moments are not isotropic at that support (tests/unit/test_pair_stress.py)."""
    n = len(x)
    v = np.zeros_like(x)
    v[:, 0] = x[:, 2]
    fv = plane_forces(x, v, np.zeros(n), rho, m, np.ones(n), z0, lx, ly, h, kern, sig)[1]
    return -fv / (lx * ly * rho0)


COLUMNS = ("time [s]", "z/H [-]", "pressure [Pa]", "viscous [Pa]", "rho u_tau^2 (1 - z/H) [Pa]",
           "-rho u'w' [Pa]", "pressure of the layer means [Pa]",
           "pressure of the fluctuations [Pa]", "p' rms [Pa]",
           "viscous term's shear factor on the arrangement [-]")


def layer_index(z, dx):
    """Per row, the number of its layer [k dx, (k + 1) dx), counted from the lowest row's."""
    k = np.floor(z / dx).astype(np.int64)
    return k - k.min()


def layer_means(z, p, dx):
    """Per row, the mean of p over the rows of its layer [k dx, (k + 1) dx)."""
    k = layer_index(z, dx)
    total = np.bincount(k, weights=p)
    count = np.bincount(k)
    return (total / np.maximum(count, 1))[k]


def snapshot_stress(path):
    """[row of COLUMNS] for each plane of a snapshot."""
    d = load(path)
    par = d["attrs"]["parameters"]
    case, phys = par["case"], par["physics"]
    depth = case["depth"]
    lx, ly = case["lx"] * depth, case["ly"] * depth
    h = phys["h_over_dx"] * phys["dx"]
    kern = KERNELS[phys["kernel"]]
    fluid = d["kind"] == 0
    x = np.ascontiguousarray(d["position"][fluid])
    v = np.ascontiguousarray(d["velocity"][fluid])
    rho, m = d["density"][fluid], d["mass"][fluid]
    nu = phys["nu"] + d["nu_t"][fluid]
    # the pressure the solver's pair term sees (momentum.py: less the still water's)
    still = phys.get("still_depth", 0.0)
    b = phys["rho0"] * phys["c0"] ** 2 / phys["gamma"]
    p = d["pressure"][fluid] - np.fromiter(
        (still_pressure(z, still, phys["rho0"], phys["gz"], b, phys["gamma"]) for z in x[:, 2]),
        float, len(x))
    p_mean = layer_means(x[:, 2], p, phys["dx"])
    u_tau2 = 9.81 * depth * math.sin(math.radians(case["slope"]))
    sig = sigma(kern, 3, h)
    out = []
    for frac in PLANES:
        z0 = frac * depth
        fp, fv = plane_forces(x, v, p, rho, m, nu, z0, lx, ly, h, kern, sig)
        fm = plane_forces(x, v, p_mean, rho, m, nu, z0, lx, ly, h, kern, sig)[0]
        ff = plane_forces(x, v, p - p_mean, rho, m, nu, z0, lx, ly, h, kern, sig)[0]
        layer = np.abs(x[:, 2] - z0) < 0.5 * phys["dx"] + 1e-12
        u = v[layer] - v[layer].mean(axis=0)
        resolved = -phys["rho0"] * float(np.mean(u[:, 0] * u[:, 2])) if layer.any() else 0.0
        near = np.abs(x[:, 2] - z0) < 2.0 * h
        rms = float(np.sqrt(np.mean((p - p_mean)[near] ** 2))) if near.any() else 0.0
        area = lx * ly
        factor = shear_factor(x, rho, m, z0, lx, ly, h, kern, sig, phys["rho0"])
        out.append((float(d["attrs"]["time"]), frac, fp / area, fv / area,
                    phys["rho0"] * u_tau2 * (1.0 - frac), resolved, fm / area, ff / area, rms,
                    factor))
    return out


def table(out_dir):
    """pair_stress.csv of every snapshot in DIR/snapshots, or where the snapshots are gone
    (the runs of the validation page keep their tables, not their particles) the rows of
    DIR/pair_stress.csv; returns the rows."""
    out_dir = Path(out_dir)
    paths = sorted((out_dir / "snapshots").glob("*.h5"))
    csv = out_dir / "pair_stress.csv"
    if not paths and csv.exists():
        return [tuple(r) for r in np.atleast_2d(np.loadtxt(csv, delimiter=",", skiprows=1))]
    rows = [r for path in paths for r in snapshot_stress(path)]
    with open(csv, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        f.writelines(",".join(repr(v) for v in r) + "\n" for r in rows)
    return rows


def figure(out_dir, runs=None, png=None):
    """DIR/pair_stress.png: the pressure and viscous parts over time at each plane, of DIR
    and of every run in `runs` ({label: dir}, each with its pair_stress.csv or snapshots),
    against the balance -rho u_tau^2 (1 - z/H); or to the file `png`."""
    out_dir = Path(out_dir)
    plt, fig, axes, dirs = row_of_panels(out_dir, runs, len(PLANES))
    for label, d, colour in dirs:
        rows = np.array(table(d))
        for ax, frac in zip(axes, PLANES):
            r = rows[np.isclose(rows[:, 1], frac)]
            ax.plot(r[:, 0], r[:, 2], "-", color=colour, label=f"{label}: pressure")
            ax.plot(r[:, 0], r[:, 3], "--", color=colour, label=f"{label}: viscous")
    for ax, frac in zip(axes, PLANES):
        ax.axhline(-rows[np.isclose(rows[:, 1], frac)][0, 4], color="k", lw=0.8,
                   label="-rho u_tau^2 (1 - z/H)")
        ax.set_title(f"z/H = {frac:g}")
    return finish(plt, fig, axes, "streamwise force on the water above, per bed area [Pa]",
                  Path(png or out_dir / "pair_stress.png"))
