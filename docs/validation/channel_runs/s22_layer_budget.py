"""What the fluid's stresses carry in a channel run's snapshots (session 22; snapshots are
not kept in the repository, so this reads a run's output directory).

    python docs/validation/channel_runs/s22_layer_budget.py DIR [T0]

Over the snapshots from T0 (s): layers one spacing thick over the depth, their means U(z),
<u'w'>(z) and <nu_T>(z); the shear stress that the molecular and eddy viscosities and the
resolved fluctuations carry, (nu + nu_T) dU/dz - <u'w'>, against the balance of a steady
channel u_tau^2 (1 - z/H); nu_T against the log law's mixing-length viscosity
kappa u_tau z (1 - z/H). Then U(z) of each snapshot at five heights: where the stress is
not carried, the water accelerates at up to g sin(theta) = u_tau^2 / H.
"""

import glob
import json
import sys

import h5py
import numpy as np

KAPPA = 0.41


def main(out, t0):
    cfg = json.load(open(out + "/config.json"))
    depth, dx = cfg["case"]["depth"], cfg["case"]["dx"]
    nu = cfg["physics"]["nu"]
    u_tau = np.sqrt(9.81 * depth * np.sin(np.radians(cfg["case"]["slope"])))
    edges = np.arange(0.0, depth + 0.5 * dx, dx)
    zc = 0.5 * (edges[1:] + edges[:-1])
    sums, times, heights = [], [], []
    for name in sorted(glob.glob(out + "/snapshots/*.h5")):
        with h5py.File(name, "r") as f:
            t = float(f.attrs["time"])
            kind = f["particles/kind"][:]
            x = f["particles/position"][:]
            v = f["particles/velocity"][:]
            nu_t = f["particles/nu_t"][:]
        wet = kind == 0
        z, u, w, nu_t = x[wet, 2], v[wet, 0], v[wet, 2], nu_t[wet]
        heights.append((t, [u[(z > a * depth) & (z < a * depth + dx)].mean() / u_tau
                            for a in (0.0, 0.2, 0.5, 0.75, 0.95)], u.mean() / u_tau))
        if t < t0:
            continue
        b = np.digitize(z, edges) - 1
        ok = (b >= 0) & (b < len(zc))
        n = np.maximum(np.bincount(b[ok], minlength=len(zc)), 1)

        def mean(q):
            return np.bincount(b[ok], q[ok], len(zc)) / n
        um, wm = mean(u), mean(w)
        sums.append((um, mean(u * w) - um * wm, mean(nu_t)))
        times.append(t)
    um, uw, nu_tm = (np.mean([s[i] for s in sums], axis=0) for i in range(3))
    dudz = np.gradient(um, zc)
    print(f"{out}: {len(times)} snapshots over {min(times):.2f}-{max(times):.2f} s, "
          f"u_tau {u_tau:.4f} m/s, nu {nu:.3g} m^2/s")
    print("  z/H   U/u_tau  -u'w'/u_tau^2  nu_T/(u_tau H)  kappa z(1-z/H)/H  "
          "carried/u_tau^2  balance 1-z/H")
    for i, zi in enumerate(zc):
        zh = zi / depth
        if 0.05 < zh < 0.95:
            carried = (nu + nu_tm[i]) * dudz[i] - uw[i]
            print(f"  {zh:.3f} {um[i] / u_tau:8.2f} {-uw[i] / u_tau ** 2:12.3f} "
                  f"{nu_tm[i] / (u_tau * depth):14.5f} {KAPPA * zh * (1 - zh):16.4f} "
                  f"{carried / u_tau ** 2:15.3f} {1 - zh:12.3f}")
    print("  t (s)  U/u_tau at z/H = 0 (first layer), 0.2, 0.5, 0.75, 0.95;  U_b/u_tau")
    for t, us, ub in heights:
        print(f"  {t:6.2f}  " + " ".join(f"{q:6.2f}" for q in us) + f";  {ub:6.2f}")


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 0.0)
