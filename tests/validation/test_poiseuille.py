"""Plane Poiseuille flow (Morris et al. 1997 set-up) at steady state: L2 <= 2 %.
The 3-D run checks the 2(d+2) viscous coefficient (with 8 instead of 10 it misses by 25 %)."""

import pytest
from errors import rel_l2


@pytest.mark.parametrize("dim,dx", [(2, 5e-5), (3, 1e-3 / 12)])
def test_poiseuille_profile(run_case, dim, dx):
    snap, res = run_case("poiseuille", dim=dim, dx=dx, t_end=0.6)
    fluid = snap["kind"] == 0
    y = snap["position"][fluid, 1]
    u = snap["velocity"][fluid, 0]
    exact = 1e-4 / (2 * 1e-6) * y * (1e-3 - y)
    err = rel_l2(u, exact)
    print(f"poiseuille {dim}-D dx = {dx:.3g} m: relative L2 velocity error {err:.4f}, "
          f"u_max {u.max():.4e} (exact {1.25e-5:.4e})")
    assert err <= 0.02
