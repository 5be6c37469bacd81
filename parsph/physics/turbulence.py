"""Smagorinsky eddy viscosity (Smagorinsky 1963), in the SPH form of the seed slides
(Issa et al. 2006) and DESIGN.md §1:

    (grad u)_a,ij = sum_b V_b (u_b,i - u_a,i) dW_ab / dx_a,j,      V_b = m_b / rho_b
    S_ij = ((grad u)_ij + (grad u)_ji) / 2,      |S| = sqrt(2 S_ij S_ij)
    nu_T,a = (Cs h)^2 |S_a|

The gradient is renormalised by the kernel-gradient correction of Bonet & Lok (1999; see
correction.py), grad u = G M^-1, so that a linear velocity field gives its exact strain
rate even on a coarse lattice (h = 1.3 dx loses 2-3 % without it). Where M is near
singular (a particle with few neighbours) the raw gradient is used.

Units: u in m/s, h in m, nu_T in m^2/s. The filter width is h, as in the seed.

Bed mixing length (Physics.mixing_depth = H > 0, a flat bed at z = 0 under water of depth
H, z the last axis: z in 3-D, y in 2-D): the length is the larger of Cs h and Prandtl's
mixing length of an open channel, l = kappa z sqrt(1 - z / H) (Nezu & Nakagawa 1993,
ch. 4; kappa = 0.41), so that nu_T = l^2 |S|. Where the resolution cannot hold the eddies that carry the bed's stress
(fewer than about 24 particles over the depth, docs/validation/channel.md), this length
carries it as a mixing-length model does: with the stress u_tau^2 (1 - z / H) of the
momentum balance the mean profile it gives is the log law, dU/dz = u_tau / (kappa z).
Above the surface (z > H) and below the bed the length is Cs h.
"""

import math

import numba as nb

from . import PAIR_MATH
from ..kernels import dw
from ..neighbours import separation
from ..particles import FLUID, WALL
from .correction import sym3_inverse
from .wall_function import KAPPA
from .walls import seen_velocity


@nb.njit(cache=True, inline="always")
def strain_norm(g00, g01, g02, g10, g11, g12, g20, g21, g22):
    """|S| = sqrt(2 S_ij S_ij) of the velocity gradient g_ij = du_i/dx_j (1/s)."""
    s01 = 0.5 * (g01 + g10)
    s02 = 0.5 * (g02 + g20)
    s12 = 0.5 * (g12 + g21)
    ss = g00 * g00 + g11 * g11 + g22 * g22 + 2.0 * (s01 * s01 + s02 * s02 + s12 * s12)
    return math.sqrt(2.0 * ss)


@nb.njit(cache=True, inline="always")
def strain_products(ux, uy, uz, rx, ry, rz):
    """u_i r_j (row by row) and r_i r_j (i <= j) of a pair, u = u_a - u_b and r = r_ab: the
    same from both particles (u and r both negated), so a pair makes them once."""
    return (ux * rx, ux * ry, ux * rz, uy * rx, uy * ry, uy * rz, uz * rx, uz * ry, uz * rz,
            rx * rx, rx * ry, rx * rz, ry * ry, ry * rz, rz * rz)


@nb.njit(cache=True, inline="always")
def strain_add(s, f, q):
    """The sums s = (G_00 .. G_22 row by row, M_00, M_01, M_02, M_11, M_12, M_22) plus one
    neighbour's terms: G_ij += (u_b - u_a)_i f r_j, M_ij -= f r_i r_j, f = V_b W'(r) / r,
    from the pair's strain_products q (both are -f q)."""
    return (s[0] - f * q[0], s[1] - f * q[1], s[2] - f * q[2], s[3] - f * q[3],
            s[4] - f * q[4], s[5] - f * q[5], s[6] - f * q[6], s[7] - f * q[7],
            s[8] - f * q[8], s[9] - f * q[9], s[10] - f * q[10], s[11] - f * q[11],
            s[12] - f * q[12], s[13] - f * q[13], s[14] - f * q[14])


STRAIN_ZERO = (0.0,) * 15


@nb.njit(cache=True, inline="always")
def strain_scatter(st, i, f, q):
    """strain_add on row i of the sums st (n, 15), in place, with the same arithmetic.
    Written out: a loop over the tuple made the force pass 1.2 times slower."""
    st[i, 0] = st[i, 0] - f * q[0]
    st[i, 1] = st[i, 1] - f * q[1]
    st[i, 2] = st[i, 2] - f * q[2]
    st[i, 3] = st[i, 3] - f * q[3]
    st[i, 4] = st[i, 4] - f * q[4]
    st[i, 5] = st[i, 5] - f * q[5]
    st[i, 6] = st[i, 6] - f * q[6]
    st[i, 7] = st[i, 7] - f * q[7]
    st[i, 8] = st[i, 8] - f * q[8]
    st[i, 9] = st[i, 9] - f * q[9]
    st[i, 10] = st[i, 10] - f * q[10]
    st[i, 11] = st[i, 11] - f * q[11]
    st[i, 12] = st[i, 12] - f * q[12]
    st[i, 13] = st[i, 13] - f * q[13]
    st[i, 14] = st[i, 14] - f * q[14]


@nb.njit(cache=True, inline="always")
def strain_row(st, i):
    """Row i of the sums st (n, 15) as the tuple smagorinsky takes."""
    return (st[i, 0], st[i, 1], st[i, 2], st[i, 3], st[i, 4], st[i, 5], st[i, 6], st[i, 7],
            st[i, 8], st[i, 9], st[i, 10], st[i, 11], st[i, 12], st[i, 13], st[i, 14])


@nb.njit(cache=True, inline="always")
def length_squared(lc2, z, depth):
    """The square of the SGS length (m^2) at height z (m) over the bed: lc2 = (Cs h)^2, or
    with a bed mixing length (depth H > 0, m) the larger of lc2 and (kappa z)^2 (1 - z / H)
    for 0 < z < H (module docstring)."""
    if depth <= 0.0 or z <= 0.0 or z >= depth:
        return lc2
    lm = KAPPA * z
    return max(lc2, lm * lm * (1.0 - z / depth))


@nb.njit(cache=True, inline="always")
def smagorinsky(s, dim, lc2):
    """nu_T = lc2 |S| from the sums of strain_add, the gradient corrected G M^-1 row by row
    (M^-1 is the identity where M is near singular); lc2 = (Cs h)^2 (m^2)."""
    g00, g01, g02, g10, g11, g12, g20, g21, g22 = s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8]
    i00, i01, i02, i11, i12, i22 = sym3_inverse(s[9], s[10], s[11], s[12], s[13], s[14], dim)
    g00, g01, g02 = (g00 * i00 + g01 * i01 + g02 * i02, g00 * i01 + g01 * i11 + g02 * i12,
                     g00 * i02 + g01 * i12 + g02 * i22)
    g10, g11, g12 = (g10 * i00 + g11 * i01 + g12 * i02, g10 * i01 + g11 * i11 + g12 * i12,
                     g10 * i02 + g11 * i12 + g12 * i22)
    g20, g21, g22 = (g20 * i00 + g21 * i01 + g22 * i02, g20 * i01 + g21 * i11 + g22 * i12,
                     g20 * i02 + g21 * i12 + g22 * i22)
    return lc2 * strain_norm(g00, g01, g02, g10, g11, g12, g20, g21, g22)


@nb.njit(cache=True, parallel=True, fastmath=PAIR_MATH)
def eddy_viscosity_pass(rows, cells, model, nu_t):
    """nu_t of every owned fluid row (0 on walls), a sweep of its own before the force pass.
    Wall neighbours contribute their wall velocity: the extrapolated one (vw) for the
    generalised boundary, else their own; with the wall function (model.wall_law) they are
    left out, and the corrected gradient is the fluid's own. The force pass makes the same
    sums, in the same order, when model.strain_in_pass."""
    x = rows.x
    v = rows.v
    vw = rows.vw
    rho = rows.rho
    mass = rows.mass
    kind = rows.kind
    owned = rows.owned
    cell = cells.cell
    ranges = cells.ranges
    h = model.h
    skip_walls = model.wall_law != 0
    r2max = 4.0 * h * h
    lc2 = (model.cs * h) * (model.cs * h)
    for a in nb.prange(x.shape[0]):
        if not owned[a]:
            continue
        if kind[a] != FLUID:
            nu_t[a] = 0.0
            continue
        s = STRAIN_ZERO
        c = cell[a]
        for k in range(9):
            for b in range(ranges[c, k, 0], ranges[c, k, 1]):
                rx, ry, rz, r2 = separation(x, a, b)
                if r2 >= r2max or r2 == 0.0:
                    continue
                if skip_walls and kind[b] == WALL:
                    continue
                r = math.sqrt(r2)
                f = mass[b] / rho[b] * (dw(r, h, model.kern, model.sig) / r)
                ubx, uby, ubz = seen_velocity(v, vw, b, model.adami and kind[b] == WALL)
                s = strain_add(s, f, strain_products(v[a, 0] - ubx, v[a, 1] - uby,
                                                     v[a, 2] - ubz, rx, ry, rz))
        lc2_a = length_squared(lc2, x[a, model.dim - 1], model.mixing_depth)
        nu_t[a] = smagorinsky(s, model.dim, lc2_a)
