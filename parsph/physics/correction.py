"""Kernel gradient correction (Bonet & Lok 1999, CMAME 180, 97).

    M_jk = sum_b V_b (x_b - x_a)_j dW_ab/dx_a,k = - sum_b V_b r_j r_k W'(r)/r,   L = M^-1

so that sum_b V_b (f_b - f_a) L grad_a W_ab is exact for a linear field f. In 2-D the z block
is the identity. Where M is near singular (a particle with few neighbours, at a free
surface) L is the identity, i.e. no correction.
"""

import math

import numba as nb

from ..kernels import dw
from ..neighbours import separation


@nb.njit(cache=True, inline="always")
def sym3_inverse(m00, m01, m02, m11, m12, m22, dim):
    """The 6 components (00, 01, 02, 11, 12, 22) of M^-1 for symmetric M, or the identity
    when det M <= 1e-3 m00 m11 m22."""
    if dim == 2:
        m22 = 1.0
    det = (m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02)
           + m02 * (m01 * m12 - m11 * m02))
    if not det > 1e-3 * m00 * m11 * m22:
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
    return sym3_inverse(m00, m01, m02, m11, m12, m22, dim)
