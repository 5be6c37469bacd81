"""The near-bed layers' heights and the wall function's share of the stress in a channel
run's snapshots (session 23; snapshots are not kept in the repository, so this reads a run's
output directory and writes DIR/layers.csv, which is kept).

    python docs/validation/channel_runs/s23_layers.py DIR [DIR ...]

Per snapshot: the mean height over dx of the fluid in the first four layers (0 < z/dx < 1,
1-2, 2-3, 3-4; 0.5, 1.5, 2.5, 3.5 on the starting lattice), and the share of rho u_tau^2
that the wall function's weights give the water, sum_a V_a |grad psi_a| / (A D) with
psi_a = sum_w V_w W_aw over the bed's lattice (V_w = dx^3), V_a = m_a / rho_a, A the bed's
area and D the lattice's sum (`psi_depth`, here; the wall function's divisor until session
24): 1 on the starting lattice but for V_a's compression, less where the water stands off
the bed. The bed stress that a run of that code reports is this share times the mean
u_tau^2 of its wall function; from session 24 on the wall function shares the walls' area
out instead, and its share is 1 on any arrangement (docs/theory.md, Wall function).
"""

import csv
import glob
import json
import sys

import h5py
import numpy as np

from parsph import kernels


def psi_depth(kern, hx, dim):
    """Sum over the fluid layers next to a flat wall of |grad psi| dx on the cubic lattice
    (fluid and wall layers at (k + 1/2) dx either side of the face, the wall as deep as the
    kernel's support), h = hx dx; dimensionless, 1/2 in the continuum."""
    reach = int(np.ceil(2.0 * hx)) + 1
    sig = kernels.sigma(kern, dim, hx)
    lateral = range(-reach, reach + 1)
    total = 0.0
    for layer in range(reach):
        g = 0.0
        for k in range(reach):
            rz = layer + 0.5 + k + 0.5
            for i in lateral:
                for j in (lateral if dim == 3 else (0,)):
                    r = np.sqrt(i * i + j * j + rz * rz)
                    if 0.0 < r < 2.0 * hx:
                        g += kernels.dw(r, hx, kern, sig) / r * rz
        total += abs(g)
    return total


def grad_psi(xf, dx, hx, kern, sig, layers):
    """|grad psi| (1/m) at fluid positions xf / dx over a flat bed of `layers` wall layers on
    the lattice ((i + 1/2) dx, (j + 1/2) dx, -(k + 1/2) dx)."""
    fx = xf[:, 0] - (np.floor(xf[:, 0] - 0.5) + 0.5)
    fy = xf[:, 1] - (np.floor(xf[:, 1] - 0.5) + 0.5)
    g = np.zeros((len(xf), 3))
    reach = int(np.ceil(2 * hx)) + 1
    for i in range(-reach, reach + 2):
        for j in range(-reach, reach + 2):
            for k in range(layers):
                r = np.stack([fx - i, fy - j, xf[:, 2] + k + 0.5], axis=1)
                d = np.linalg.norm(r, axis=1)
                ok = d < 2 * hx
                fac = np.zeros(len(xf))
                fac[ok] = [kernels.dw(q * dx, hx * dx, kern, sig) / (q * dx) for q in d[ok]]
                g += (fac * dx ** 3 * dx)[:, None] * r
    return np.linalg.norm(g, axis=1)


def main(out):
    cfg = json.load(open(out + "/config.json"))
    c, ph = cfg["case"], cfg["physics"]
    dx, hx = c["dx"], c["h_over_dx"]
    area = c["lx"] * c["ly"] * c["depth"] ** 2
    kern = kernels.NAMES[ph["kernel"]]
    sig = kernels.sigma(kern, 3, hx * dx)
    depth_sum = psi_depth(kern, hx, 3)
    layers = int(np.ceil(2 * hx))
    rows = []
    for name in sorted(glob.glob(out + "/snapshots/*.h5")):
        with h5py.File(name, "r") as f:
            t = float(f.attrs["time"])
            kind = f["particles/kind"][:]
            x = f["particles/position"][:]
            vol = f["particles/mass"][:] / f["particles/density"][:]
        z = x[kind == 0, 2] / dx
        heights = [z[(z > k) & (z < k + 1)].mean() for k in range(4)]
        near = (kind == 0) & (x[:, 2] < 2 * hx * dx + 0.5 * dx)
        share = (grad_psi(x[near] / dx, dx, hx, kern, sig, layers) * vol[near]).sum() / (
            area * depth_sum)
        rows.append([t] + heights + [share])
        print(f"{out}: t {t:6.2f} s  layers at " + " ".join(f"{q:.4f}" for q in heights)
              + f" dx  share {share:.4f}")
    with open(out + "/layers.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "layer0_dx", "layer1_dx", "layer2_dx", "layer3_dx", "share"])
        w.writerows([[f"{v:.6g}" for v in r] for r in rows])


if __name__ == "__main__":
    for d in sys.argv[1:]:
        main(d)
