"""The Bonet-Lok inverse: used where the neighbours fill the kernel (the bulk, a free
surface, an edge, a corner), refused where they lie in one plane, so that a sheet of splash
particles cannot magnify a gradient without bound (the dam break's nu_T reached 2e8 m^2/s
at t = 0.84 s with the former relative test)."""

import numpy as np
import pytest

from parsph.physics.correction import LAMBDA_MIN, sym3_inverse

IDENTITY = (1.0, 0.0, 0.0, 1.0, 0.0, 1.0)


def full(c):
    m00, m01, m02, m11, m12, m22 = c
    return np.array([[m00, m01, m02], [m01, m11, m12], [m02, m12, m22]])


@pytest.mark.parametrize("eig", [(1, 1, 1), (1, 1, 0.5), (1, 0.5, 0.5), (0.5, 0.5, 0.5),
                                 (1.2, 0.9, 0.3)])
def test_filled_neighbourhoods_are_inverted(eig):
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    m = q @ np.diag(eig) @ q.T
    inv = full(sym3_inverse(m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2], 3))
    assert np.allclose(inv @ m, np.eye(3), atol=1e-12)


@pytest.mark.parametrize("small", [0.0, 1e-9, 1e-3, 0.5 * LAMBDA_MIN])
def test_a_sheet_of_particles_is_not_inverted(small):
    rng = np.random.default_rng(4)
    q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    m = q @ np.diag([1.0, 1.0, small]) @ q.T
    got = sym3_inverse(m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2], 3)
    # the former test (det M > 1e-3 m00 m11 m22) passes such a sheet when it lies along an axis
    print(f"smallest eigenvalue {small:g}: inverse refused, largest entry of M^-1 would be "
          f"{np.abs(np.linalg.pinv(m)).max():.3g}")
    assert got == IDENTITY


def test_two_dimensions():
    assert sym3_inverse(0.5, 0.0, 0.0, 0.5, 0.0, 0.0, 2) == (2.0, 0.0, 0.0, 2.0, 0.0, 1.0)
    assert sym3_inverse(1.0, 0.0, 0.0, 1e-6, 0.0, 0.0, 2) == IDENTITY


def test_no_neighbour_is_not_inverted():
    # a particle alone among walls (the wall function leaves walls out of the strain rate):
    # M = 0 must not be inverted (0 / 0 made nu_T NaN in the dam break at t = 0.51 s)
    assert sym3_inverse(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3) == IDENTITY
    assert sym3_inverse(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2) == IDENTITY
