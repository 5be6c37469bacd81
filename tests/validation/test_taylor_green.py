"""2-D Taylor-Green vortex, Re = 100: decay of max |u| against exp(-8 pi^2 t / Re) at t = 1,
for nx = 25, 50, 100: error <= 5 % at nx = 50, and decreasing with nx.

Delta-SPH with shifting alone misses the decay by ~50 % (the stretched lattice biases the
SPH divergence, see docs/theory.md); the case's defaults add the Bonet-Lok corrected
divergence in the continuity equation, which closes the gap."""

import math

import numpy as np


def test_taylor_green_decay_converges(run_case):
    errors = {}
    for nx in (25, 50, 100):
        snap, _ = run_case("taylor_green", nx=nx, t_end=1.0)
        t = snap["attrs"]["time"]
        umax = np.linalg.norm(snap["velocity"], axis=1).max()
        errors[nx] = umax / math.exp(-8 * math.pi ** 2 * t / 100.0) - 1.0
    print("Taylor-Green Re = 100, max|u| error at t = 1: "
          + ", ".join(f"nx = {nx}: {100 * e:+.2f} %" for nx, e in errors.items()))
    assert abs(errors[50]) <= 0.05
    assert abs(errors[25]) > abs(errors[50]) > abs(errors[100])
