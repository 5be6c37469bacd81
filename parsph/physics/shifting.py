"""Particle shifting (Lind et al. 2012 in the form of Skillen et al. 2013, with the
free-surface switch of DualSPHysics and Lind's tangential shift next to a free surface).

    C_a = sum_b V_b W_ab,       grad C_a = sum_b V_b grad_a W_ab
    delta u_a = - A h |u_a| grad C_a         (m/s; delta r_a = dt delta u_a at the next drift)

Free surface. A particle is at a free surface where the divergence of position
div r_a = - sum_b V_b r_ab . grad_a W_ab, about d in the bulk and towards d/2 at a surface,
is at most 1.5 in 2-D and 2.75 in 3-D (DualSPHysics' thresholds); it is not shifted. Why not
d - 0.5 in 3-D: on a disordered arrangement at h = 1.3 dx the bulk's div r is about 2.8 and
the free surface layer's about 2.1, with a tenth of its particles above 2.5 (the turbulent
channel, cases/channel.py). A particle with a neighbour that was at the surface at the last
evaluation (its `surface` flag; one evaluation late, as nu_T is with the lagged strain rate)
is shifted along the surface only (Lind et al. 2012): the component of delta u_a along
n_a = sum_(b at the surface) V_b grad_a W_ab, the direction towards its surface neighbours,
is taken out. Without it the particles under the surface layer, whose kernels reach out of
the water, are shifted up along the concentration gradient every step, at A h |u| |grad C|:
0.035 m/s on a lattice under a flat surface with A = 2 and |u| = 0.5 m/s
(tests/unit/test_shifting.py), where the shift of the bulk of a lattice is nil.

Not included: a shift in the continuity equation. The shift moves particles of fixed mass
without telling their densities, and in the turbulent channel (cases/channel.py, H / dx = 12,
A = 2) the shifted water spreads: the bulk's sum of V_b W_ab falls to 0.93-0.94 where a
lattice has 1.01, the top layer stands half a spacing higher and the column's pressure
above the still water's. Both consistent forms were tried (docs/validation/channel.md,
"Shifting made consistent"): the particle taking the water's density where it goes,
drho_a/dt += delta u_a . grad rho_a (the quasi-Lagrangian continuity of ALE formulations),
changed neither the rise nor anything else measured; continuity with u + delta u
(drho_a/dt -= rho_a div(delta u)_a, a particle's volume following the shift) kept the
column's height and its sum at 1.01, but gave twice the velocity noise of the unshifted run
and made the Taylor-Green vortex blow up at t = 0.2-0.26 s. The tangential shift alone does
not stop the rise either (top layer at 1.022 H against 1.019 H without it): the layers under
the surface are not what lifts it, nor is the shift's mean over a layer (taken out, the
column rises as far). The shift is a descent of sum_ab V_a V_b W_ab (d/dt of it is
2 sum_a V_a delta u_a . grad C_a <= 0), which a free surface lets fall by spreading; what
holds the column together is its weight carried through the arrangement, which the channel's
exact still-water gradient takes away. Giving it back (the whole pressure in the vertical
pair terms, session 16, removed) makes the arrangement resist rotation: the channel's rolls
reverse within 0.3 s (docs/validation/channel.md, "What resists the rolls"). The shift itself
does not resist them (tests/validation/test_channel_rolls.py).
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


@nb.njit(cache=True, inline="always")
def surface_add(g, i, f, rx, ry, rz):
    """A neighbour at the free surface: its V_b grad_a W_ab into the sums g's last three
    columns (the direction of n_a); f = V_b W'(r) / r."""
    g[i, 4] += f * rx
    g[i, 5] += f * ry
    g[i, 6] += f * rz


@nb.njit(cache=True, inline="always")
def shift_velocity(g, i, coeff):
    """delta u of the row with sums g[i] (coeff = - A h |u|): along the surface only where
    the row has neighbours at the surface."""
    sx = coeff * g[i, 0]
    sy = coeff * g[i, 1]
    sz = coeff * g[i, 2]
    nx = g[i, 4]
    ny = g[i, 5]
    nz = g[i, 6]
    n2 = nx * nx + ny * ny + nz * nz
    if n2 > 0.0:
        f = (sx * nx + sy * ny + sz * nz) / n2
        sx -= f * nx
        sy -= f * ny
        sz -= f * nz
    return sx, sy, sz
