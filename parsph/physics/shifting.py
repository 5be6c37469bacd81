"""Particle shifting (Lind et al. 2012 in the form of Skillen et al. 2013, with the
free-surface switch of DualSPHysics), pair terms and the per-particle displacement.

    C_a = sum_b V_b W_ab,       grad C_a = sum_b V_b grad_a W_ab
    delta r_a = - A h |u_a| dt grad C_a

The displacement is switched off where the particle is near a free surface, detected by the
divergence of position div r_a = - sum_b V_b r_ab . grad_a W_ab, which is d in the bulk and
drops towards d/2 at a surface: shifting applies only where div r_a > d - 0.5.
"""

import numba as nb


@nb.njit(cache=True, inline="always")
def surface_threshold(dim):
    return dim - 0.5
