"""Hydrostatic tank settled to t = 2 s: p = rho g depth (relative L2 <= 3 % below the two top
layers), no fluid particle in or through a wall; probes read rho g d and the depth."""

import numpy as np
import pytest
from errors import rel_l2


@pytest.mark.parametrize("dim,wall", [(2, "adami"), (3, "adami")])
def test_hydrostatic_pressure(run_case, dim, wall):
    dx = 0.05
    snap, res = run_case("hydrostatic", dim=dim, wall=wall, dx=dx, breadth=0.4, t_end=2.0)
    up = dim - 1
    fluid = snap["kind"] == 0
    z = snap["position"][fluid, up]
    p = snap["pressure"][fluid]
    assert snap["attrs"]["time"] >= 2.0
    exact = 1000.0 * 9.81 * (1.0 - z)
    below = z < 1.0 - 2 * dx
    err = rel_l2(p[below], exact[below])
    print(f"hydrostatic {dim}-D {wall}: relative L2 pressure error {err:.4f} "
          f"({below.sum()} particles, t = {snap['attrs']['time']:.3f} s)")
    assert err <= 0.03
    # no fluid in or through the walls: fluid stays inside the tank's inner box
    x = snap["position"][fluid]
    assert z.min() > 0.0
    assert x[:, 0].min() > 0.0 and x[:, 0].max() < 1.0


def test_hydrostatic_probes(run_case, tmp_path):
    snap, res = run_case("hydrostatic", dim=2, t_end=2.0)
    data = np.genfromtxt(tmp_path / "hydrostatic" / "probes.csv", delimiter=",", names=True)
    last = data[-1]
    p_exact = 1000.0 * 9.81 * 0.9
    p_err = abs(last["p_bottom_p_Pa"] / p_exact - 1)
    h_err = abs(last["height_m"] - 1.0)
    print(f"probe at depth 0.9 m: {last['p_bottom_p_Pa']:.1f} Pa (exact {p_exact:.1f}, "
          f"error {p_err:.4f}); gauge {last['height_m']:.4f} m (error {h_err:.4f} m)")
    assert p_err <= 0.03
    assert h_err <= 0.05
