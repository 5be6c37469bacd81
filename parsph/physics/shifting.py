"""Particle shifting (Lind et al. 2012 in the form of Skillen et al. 2013, with the
free-surface switch of DualSPHysics), pair terms and the per-particle displacement.

    C_a = sum_b V_b W_ab,       grad C_a = sum_b V_b grad_a W_ab
    delta r_a = - A h |u_a| dt grad C_a

The displacement is switched off where the particle is near a free surface, detected by the
divergence of position div r_a = - sum_b V_b r_ab . grad_a W_ab, which is about d in the bulk
and drops towards d/2 at a surface: shifting applies only where div r_a exceeds 1.5 in 2-D and
2.75 in 3-D (DualSPHysics' thresholds). Why not d - 0.5 in 3-D: on a disordered arrangement
at h = 1.3 dx the bulk's div r is about 2.8 and the free surface layer's about 2.1, with a
tenth of its particles above 2.5 (the turbulent channel, cases/channel.py); those were
shifted up along their strong concentration gradient, and within 1.5 s the surface layer
stood a spacing above the water below it, held up by a pressure excess of rho g dx.
"""

import numba as nb


@nb.njit(cache=True, inline="always")
def surface_threshold(dim):
    return 1.5 if dim == 2 else 2.75


@nb.njit(cache=True, inline="always")
def gradient_add(g, i, f, rx, ry, rz, r2):
    """One neighbour's terms on row i of the sums g (grad C, then the sum of
    r_ab . grad_a W_ab): f = V_b W'(r) / r."""
    g[i, 0] += f * rx
    g[i, 1] += f * ry
    g[i, 2] += f * rz
    g[i, 3] -= f * r2
