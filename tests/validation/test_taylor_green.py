"""2-D Taylor-Green vortex, Re = 100, at t = 1 for nx = 25, 50, 100, measured by figures of
the whole velocity field (volume-weighted over every particle), not by one particle's speed:

- amplitude: the projection of u on the exact mode, A = sum V u . phi / sum V phi . phi,
  against u0 exp(-8 pi^2 t / Re): the decay rate;
- L2 error: ||u - u_exact|| / ||u_exact|| over the particles, with the observed order of
  convergence between the resolutions.

Measured on an Intel Xeon (AVX-512) since the tangential shift next to particles flagged at
a surface (session 14): amplitude -0.07 / -0.50 / +0.19 %, L2 4.57 / 2.72 / 1.41 % (order
0.75, 0.95); with NUMBA_CPU_NAME=generic -0.07 / -0.48 / +0.21 %, 4.57 / 2.75 / 1.39 % (0.73,
0.98). Before it, on an AMD EPYC (AVX2), the same with NUMBA_CPU_NAME=generic: amplitude
+0.59 / +0.99 / +1.12 %, L2 4.26 / 3.14 / 2.36 % (order 0.44, 0.41). Initial positions perturbed by
1e-12 m (what other last bits do to a particle run) moved them to +0.59 / +1.28 / +1.42 %
and 4.26 / 3.07 / 2.48 % (order 0.47, 0.31), while max |u| went from -1.09 / +1.24 / +0.32 %
to -1.09 / +1.06 / +0.67 %: that figure ranks its three values by noise. The bounds below
leave room for such changes. The order is low because part of the error does not shrink
with dx: the amplitude error (about -3.6 % at t = 0.25 at every resolution) comes from the
start of a weakly compressible run at c0 = 10 u0 (Mach 0.1), not from the spacing.

Delta-SPH with shifting alone misses the decay by ~50 % (the stretched lattice biases the
SPH divergence, see docs/theory.md); the case's defaults add the Bonet-Lok corrected
divergence in the continuity equation, which closes the gap."""

import math

import numpy as np
from errors import case_module

from parsph.config import resolve


def field_errors(snap, p, module):
    """(amplitude error, relative L2 error) of a snapshot's velocity field."""
    t = snap["attrs"]["time"]
    vol = (snap["mass"] / snap["density"])[:, None]
    phi = module.mode(snap["position"], p)
    u = snap["velocity"]
    exact = p.u0 * module.decay(t, p) * phi
    amplitude = np.sum(vol * u * phi) / np.sum(vol * phi * phi)
    l2 = math.sqrt(np.sum(vol * (u - exact) ** 2) / np.sum(vol * exact ** 2))
    return amplitude / (p.u0 * module.decay(t, p)) - 1.0, l2


def test_taylor_green_decay_converges(run_case):
    module = case_module("taylor_green")
    amp, l2 = {}, {}
    for nx in (25, 50, 100):
        snap, _ = run_case("taylor_green", nx=nx, t_end=1.0)
        p = resolve(module.Params, {"nx": str(nx), "t_end": "1.0"})
        amp[nx], l2[nx] = field_errors(snap, p, module)
    orders = [math.log2(l2[25] / l2[50]), math.log2(l2[50] / l2[100])]
    overall = math.log2(l2[25] / l2[100]) / 2
    print("Taylor-Green Re = 100 at t = 1: "
          + ", ".join(f"nx = {nx}: amplitude {100 * amp[nx]:+.2f} %, L2 {100 * l2[nx]:.2f} %"
                      for nx in amp)
          + f"; observed order {orders[0]:.2f}, {orders[1]:.2f} (25 -> 100: {overall:.2f})")
    assert all(abs(a) <= 0.03 for a in amp.values())
    assert l2[100] <= 0.035
    assert all(order >= 0.14 for order in orders)  # the error drops by >= 10 % per doubling
    assert overall >= 0.25
