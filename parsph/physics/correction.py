"""Kernel gradient correction (Bonet & Lok 1999, CMAME 180, 97).

    M_jk = sum_b V_b (x_b - x_a)_j dW_ab/dx_a,k = - sum_b V_b r_j r_k W'(r)/r,   L = M^-1

so that sum_b V_b (f_b - f_a) L grad_a W_ab is exact for a linear field f. In 2-D the z block
is the identity. Where M is near singular (a particle with few neighbours, or all of them
in one plane or line) L is the identity, i.e. no correction.
"""

import math

import numba as nb

from ..kernels import dw
from ..neighbours import separation


# M is dimensionless and near the identity inside the fluid (about 1/2 along the normal
# at a free surface, at an edge or a corner); below this bound on its smallest eigenvalue
# the inverse would magnify the gradient along a direction with almost no neighbours (a
# sheet of splash particles in one plane made nu_T reach 2e8 m^2/s in the dam break at
# t = 0.84 s, when the test was det M > 1e-3 m00 m11 m22, which such a sheet passes), so
# the raw gradient is used there: the correction magnifies by at most 1 / LAMBDA_MIN.
LAMBDA_MIN = 0.1


@nb.njit(cache=True, inline="always")
def sym3_inverse(m00, m01, m02, m11, m12, m22, dim, lambda_min=LAMBDA_MIN):
    """The 6 components (00, 01, 02, 11, 12, 22) of M^-1 for symmetric M, or the identity
    unless M's smallest eigenvalue is at least lambda_min. The test uses the bound
    lambda_min >= det M / (tr M / 2)^2 in 3-D (lambda_min = det M / lambda_max >= det / tr
    in 2-D), so it needs no eigenvalues; with LAMBDA_MIN it passes the bulk, a free surface,
    an edge and a corner (eigenvalues 1 or 1/2: det / (tr / 2)^2 >= 0.22) and refuses a
    sheet. lambda_min = 0 keeps the earlier, scale-free test det M > 1e-3 m00 m11 m22, which
    only refuses an exactly degenerate M (the continuity correction, see correction_matrix)."""
    if dim == 2:
        m22 = 1.0
    det = (m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02)
           + m02 * (m01 * m12 - m11 * m02))
    if lambda_min == 0.0:
        bound = 1e-3 * m00 * m11 * m22
    elif dim == 2:
        bound = lambda_min * (m00 + m11)
    else:
        half = 0.5 * (m00 + m11 + m22)
        bound = lambda_min * half * half
    if not det > bound:  # also refuses M = 0 (no neighbour)
        return 1.0, 0.0, 0.0, 1.0, 0.0, 1.0
    return ((m11 * m22 - m12 * m12) / det, (m02 * m12 - m01 * m22) / det,
            (m01 * m12 - m02 * m11) / det, (m00 * m22 - m02 * m02) / det,
            (m01 * m02 - m00 * m12) / det, (m00 * m11 - m01 * m01) / det)


@nb.njit(cache=True, inline="always")
def correction_matrix(x, rho, mass, ranges, c, a, h, kern, sig, dim):
    """L = M^-1 of row a (in cell c) from its neighbours, as 6 symmetric components."""
    r2max = 4.0 * h * h
    m00 = m01 = m02 = m11 = m12 = m22 = 0.0
    for k in range(9):
        for b in range(ranges[c, k, 0], ranges[c, k, 1]):
            rx, ry, rz, r2 = separation(x, a, b)
            if r2 >= r2max or r2 == 0.0:
                continue
            f = mass[b] / rho[b] * dw(math.sqrt(r2), h, kern, sig) / math.sqrt(r2)
            m00 -= f * rx * rx
            m01 -= f * rx * ry
            m02 -= f * rx * rz
            m11 -= f * ry * ry
            m12 -= f * ry * rz
            m22 -= f * rz * rz
    # the continuity correction keeps the scale-free test it was validated with (the
    # Taylor-Green decay): there the bound of LAMBDA_MIN refuses particles lined up near
    # the stagnation points and the decay's convergence from nx = 50 to 100 is lost (L2
    # 3.06 -> 2.96 % instead of 3.14 -> 2.36 %)
    return sym3_inverse(m00, m01, m02, m11, m12, m22, dim, 0.0)
