"""2-D Taylor-Green vortex, Re = 100: decay of max |u| against exp(-8 pi^2 t / Re) at t = 1.

The bar of the engine issue is 5 % at nx = 50, decreasing with nx. The present scheme
(continuity + delta-SPH + shifting) misses it: the lattice is stretched anisotropically at
the saddle points, the uncorrected SPH divergence of a trace-free strain is then biased
(mean density rises ~4 % by t = 0.15) and particles line up along the unstable manifolds.
The test states the bar and is marked as an expected failure until the scheme meets it
(strict: it fails loudly once it passes, so the marker must then go)."""

import math

import numpy as np
import pytest


def amplitude_error(run_case, nx):
    snap, _ = run_case("taylor_green", nx=nx, t_end=1.0)
    t = snap["attrs"]["time"]
    umax = np.linalg.norm(snap["velocity"], axis=1).max()
    return umax / math.exp(-8 * math.pi ** 2 * t / 100.0) - 1.0


@pytest.mark.xfail(strict=True, reason="TG decay error is ~50 % at nx = 50 (see docstring)")
def test_taylor_green_decay_nx50(run_case):
    err = amplitude_error(run_case, 50)
    print(f"Taylor-Green nx = 50: max|u| error at t = 1: {100 * err:+.1f} %")
    assert abs(err) <= 0.05
