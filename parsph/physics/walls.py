"""Wall boundary conditions on fixed boundary particles.

- Dynamic boundary particles (Crespo, Gomez-Gesteira & Dalrymple 2007): walls obey the
  continuity equation and the EOS like fluid, with their own (prescribed) velocity; nothing
  here, see forces.py. Their density is kept >= rho0 so that walls never attract fluid (as
  DualSPHysics does).
- Generalised wall boundary (Adami, Hu & Adams 2012, JCP 231, eq. 27-28): the wall pressure
  is extrapolated from the fluid,

      p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf,

  the wall density follows from p_w through the EOS, and the wall velocity seen by the
  viscous term is mirrored for no slip, u_w~ = 2 u_w - sum_f u_f W_wf / sum_f W_wf.
  With a floor (Physics.wall_pressure_floor) p_w = max(p_w, p_background): the wall pushes
  but never pulls, the rule the dynamic boundaries' density floor applies.
  Over still water of known depth (Physics.still_depth > 0, still_water.py) the fluid's
  departure from it is extrapolated and the still water's own pressure is exact at the wall:
  p_w = p_s(z_w) + (sum_f (p_f - p_s(z_f)) W_wf + g . sum_f (rho_f - rho_s(z_f)) r_wf W_wf)
  / sum_f W_wf. The same to first order; the linear extrapolation of p_s itself leaves the
  bed's first and second wall rows 0.03 and 0.13 Pa under p_s, its second-order remainder
  (the channel at H / dx = 12, whose bed stress is 1 Pa).

The wall function's share of each wall particle (with Physics.wall_law, any boundary): a wall
particle standing for the area A_w of a wall face (Rows.area, from the case's geometry) gets

    share_w = rho0 A_w / max(sum_f m_f W_wf, theta S_1)   (1/m; 0 without fluid neighbours),

and a fluid particle a takes the stress rho0 u_tau^2 over the area A_w m_a W_aw / max(...)
of each wall neighbour, its acceleration u_tau^2 sum_w share_w W_aw (forces.py).
S_1 is the sum that one layer of water on the cubic lattice gives a wall of the first row
(`one_layer_sum`), theta = Physics.wall_wet_layer (model.wet_sum = theta S_1): a wall under
at least theta of a layer of water is wet and its whole area goes to the fluid over it,
however that fluid is arranged, so that along a submerged bed the stress's force is rho0
u_tau^2 times the bed's area exactly; a wall under less (beside the edge of a sheet, ahead
of a front) gives its area in proportion, so that the dry wall within the kernel's reach of
an edge does not pull on the water (theta = 0.5: the water over half a bed takes the wetted
area plus 0.42 dx along each edge, 2.0 dx with theta = 0; tests/unit/test_wall_function.py;
docs/validation/channel.md, "The wall function's area").
"""

import math

import numba as nb

from . import PAIR_MATH
from ..kernels import sigma, w
from ..neighbours import separation
from ..particles import FLUID, WALL
from .eos import tait_density
from .still_water import still_density_at, still_pressure_at, with_still_water


def one_layer_sum(kern, h_over_dx, dim):
    """sum_f dx^dim W_wf over one layer of fluid on the cubic lattice of spacing dx, from a
    wall particle of the first row (the layer one spacing above it: dx/2 either side of the
    face): dimensionless, times rho0 the wall's sum_f m_f W_wf under one layer of water
    (kg/m^3). 0.2097 for the Wendland kernel at h = 1.3 dx in 3-D (the whole half-space of
    water gives 1.017 times it), 0.2117 in 2-D."""
    h = h_over_dx
    sig = sigma(kern, dim, h)
    reach = int(math.ceil(2.0 * h))
    lateral = range(-reach, reach + 1)
    return sum(w(math.sqrt(i * i + j * j + 1.0), h, kern, sig)
               for i in lateral for j in (lateral if dim == 3 else (0,)))


@nb.njit(cache=True, inline="always")
def seen_velocity(v, vw, b, mirrored):
    """The velocity of neighbour b in the viscous and strain-rate sums: the extrapolated
    no-slip velocity vw of a generalised wall (mirrored), else its own."""
    if mirrored:
        return vw[b, 0], vw[b, 1], vw[b, 2]
    return v[b, 0], v[b, 1], v[b, 2]


def wall_pass(rows, cells, model, fluid_before):
    """The wall pass (`_wall_pass`) on the rows with the still water's columns where the model
    has one (still_water.with_still_water)."""
    _wall_pass(with_still_water(rows, model), cells, model, fluid_before)


@nb.njit(cache=True, parallel=True, fastmath=PAIR_MATH)
def _wall_pass(rows, cells, model, fluid_before):
    """What every owned wall row takes from its fluid neighbours (records.py: Rows, Cells,
    Model): with generalised walls (model.adami) p, rho and vw (walls at rest: a_w = 0), p no
    lower than model.p_floor, and a wall with no fluid neighbour gets p = p_background, rho
    = rho0, vw = v; with the wall function (model.wall_law) its share (module docstring).
    fluid_before[r] counts the fluid rows before row r: a wall whose neighbour ranges hold
    no fluid (most of a tank's walls) is settled without visiting its neighbours."""
    x = rows.x
    v = rows.v
    vw = rows.vw
    rho = rows.rho
    p = rows.p
    mass = rows.mass
    area = rows.area
    share = rows.share
    p_pow = rows.p_pow
    rho_pow = rows.rho_pow
    kind = rows.kind
    owned = rows.owned
    cell = cells.cell
    ranges = cells.ranges
    h = model.h
    kern = model.kern
    sig = model.sig
    gx = model.gx
    gy = model.gy
    gz = model.gz
    rho0 = model.rho0
    b = model.b
    gamma = model.gamma
    pb = model.pb
    p_floor = model.p_floor
    still_depth = model.still_depth
    adami = model.adami
    wall_law = model.wall_law
    wet_sum = model.wet_sum
    dim = model.dim
    n = x.shape[0]
    r2max = 4.0 * h * h
    for a in nb.prange(n):
        if not owned[a] or kind[a] != WALL:
            continue
        # a dynamic boundary's wall needs this pass only for a share of the wall function
        shares = wall_law and area[a] > 0.0
        if not (adami or shares):
            continue
        sw = 0.0
        sm = 0.0
        sp = 0.0
        sr0 = sr1 = sr2 = 0.0
        su0 = su1 = su2 = 0.0
        c = cell[a]
        wet = 0
        for k in range(9):
            wet += fluid_before[ranges[c, k, 1]] - fluid_before[ranges[c, k, 0]]
        for k in range(9 if wet > 0 else 0):
            for f in range(ranges[c, k, 0], ranges[c, k, 1]):
                if kind[f] != FLUID:
                    continue
                rx, ry, rz, r2 = separation(x, a, f)
                if r2 >= r2max:
                    continue
                wf = w(math.sqrt(r2), h, kern, sig)
                sm += mass[f] * wf
                pf = p[f]
                rf = rho[f]
                if still_depth > 0.0:
                    zf = x[f, dim - 1]
                    pf -= still_pressure_at(zf, still_depth, b, p_pow[f])
                    rf -= still_density_at(rho0, rho_pow[f])
                sw += wf
                sp += pf * wf
                sr0 += rf * rx * wf
                sr1 += rf * ry * wf
                sr2 += rf * rz * wf
                su0 += v[f, 0] * wf
                su1 += v[f, 1] * wf
                su2 += v[f, 2] * wf
        if wall_law:
            share[a] = rho0 * area[a] / max(sm, wet_sum) if sm > 0.0 and shares else 0.0
        if not adami:
            continue
        if sw > 0.0:
            pw = (sp + gx * sr0 + gy * sr1 + gz * sr2) / sw
            if still_depth > 0.0:
                pw += still_pressure_at(x[a, dim - 1], still_depth, b, p_pow[a])
            pw = max(pw, p_floor)
            vw[a, 0] = 2.0 * v[a, 0] - su0 / sw
            vw[a, 1] = 2.0 * v[a, 1] - su1 / sw
            vw[a, 2] = 2.0 * v[a, 2] - su2 / sw
        else:
            pw = pb
            vw[a, 0] = v[a, 0]
            vw[a, 1] = v[a, 1]
            vw[a, 2] = v[a, 2]
        p[a] = pw
        rho[a] = tait_density(pw, rho0, b, gamma, pb)
