"""The force pass: continuity, momentum and the shifting gradient in one sweep over the
pairs of particles (terms in continuity.py, momentum.py, shifting.py).

Every pair within the support is evaluated once and its terms are added to both particles
(Newton's third law; the density diffusion's psi and everything with the other particle's
mass or volume is computed from each side, as the other particle sees it: r and u negated,
which is exact). Rows are walked in their (cell, id) order, owned and halo alike, each with
the neighbours after it in that order, and pairs with no owned row are skipped: every owned
particle then receives its pair terms in the order of its neighbours on any number of ranks
(the rows before it that are its neighbours are all on its rank, in the same order), so
the results keep their bits across decompositions.

Threads: the rows are cut into contiguous bands of about equal work, one for each thread
(band_pass). A band's walk begins at the first row that can be a neighbour of one of its
rows; the rows before the band give its rows their side of those pairs, in row order, before
the band's own rows walk theirs, and a band's row takes only its own side of a pair with a
row after the band. Each side of a pair is computed by the same code whichever band walks
it, and each row still gets its terms in the order of its neighbours, so the bits do not
depend on the number of threads either. The pairs across a band's edges are computed from
each side (their shared part twice): 7 % more work on 2 bands at dx = 0.04.

Fluid rows get drho/dt, du/dt (including gravity) and the shifting displacement rate
(m/s; multiplied by dt at the next drift). The shifting speed is max(|u_a|, shift_u), with
shift_u the global max |u| of the last step: Skillen's |u_a| alone vanishes at stagnation
points, which is where particles cluster. Dynamic-boundary wall rows get drho/dt from the
continuity equation only; generalised-boundary walls get nothing (their density comes from
the wall pass). Density diffusion acts between fluid particles only. With `wall_law` (a
mode of wall_function.py) the tangential stress of the walls is the log law's, from the
particle's own velocity or (model.wall_sample > 0) from the velocity sampled at the seed's
point M; the fluid-wall viscous force is dropped (WALL_LAW_TANGENTIAL) or only its
component along the wall normal is kept (WALL_LAW_NORMAL_VISCOSITY).

With model.strain_in_pass the same sweep makes the strain-rate sums of the Smagorinsky
model (turbulence.py, same terms in the same order) and writes nu_T into rates.nu_t for
the next evaluation: one neighbour sweep per step, the eddy viscosity lagging one step
(as DualSPHysics does for its SPS stress).

rates.wall gets the acceleration of every fluid row by the walls: their pressure and
viscous terms and the wall function's stress. Along a flat bed, summed over the fluid, it
is the wall stress times the bed's area over rho (statistics.py): what balances the
driving force in a momentum budget of the layer.

Compiled for its switches: the model's fields that select code (dimension, kernel, density
diffusion, boundary, wall-law mode, strain rate in the pass, shifting, renormalisation;
`switches`) are constants of the compiled pass, one compilation for each set that a process
meets (cached on disk by Numba like the other kernels), so that the code of the options
that are off is gone from the pair loop: the force pass of the dam break at dx = 0.04 is
9 % faster (docs/performance.md). Results keep their bits across ranks and threads (every
rank and band runs the same compiled pass); against a pass with run-time switches they
differ in the last bits, where a product that a dead branch shared is now fused into an FMA.
"""

import math
import types

import numba as nb

from . import PAIR_MATH
from ..kernels import dw
from ..kernels import w as w_kernel  # w names the wall row in the pair loop
from ..neighbours import separation
from ..particles import FLUID, fluid_prefix
from .continuity import (DDT_FOURTAKAS, DDT_NONE, density_differences, diffusion_factor,
                         divergence_term)
from .correction import correction_matrix
from .momentum import (
    pair_pressure,
    pair_viscosity,
    pressure_factor,
    viscous_factor,
)
from .still_water import still_density_at, still_pressure_at, with_still_water
from .bands import pair_sums
from .shifting import gradient_add, shift_velocity, surface_add, surface_threshold
from .turbulence import (
    STRAIN_ZERO,
    length_squared,
    smagorinsky,
    strain_add,
    strain_products,
    strain_row,
    strain_scatter,
)
from .wall_function import (
    WALL_LAW_NORMAL_VISCOSITY,
    normal_axis,
    normal_part,
    sampled_shear,
    sampled_velocity,
    wall_distance,
    wall_shear,
)
from .walls import seen_velocity


def force_evaluation(rows, cells, model, rates, fluid_before=None, bands=None):
    """The force pass with its sums (allocated here) in `bands` bands (default: one for each
    Numba thread; the results do not depend on it); fluid_before: see Sums (made here when
    not given)."""
    if fluid_before is None:
        fluid_before = fluid_prefix(rows.kind)
    rows = with_still_water(rows, model)
    bands = nb.get_num_threads() if bands is None else bands
    force_pass_for(model)(rows, cells, model, rates,
                          pair_sums(model, cells, rows.kind, fluid_before, bands))


@nb.njit(cache=True, inline="always")
def row_state(rows, a, model):
    """What the pair terms take of row a: rho (kg/m^3), m (kg), V = m/rho (m^3),
    (p - p_s)/rho^2 with p_s the still water's pressure (m^5/(kg s^2)), nu_0 + nu_T (m^2/s)."""
    rho_a = rows.rho[a]
    m = rows.mass[a]
    p = rows.p[a] - still_pressure_at(rows.x[a, model.dim - 1], model.still_depth, model.b,
                                      rows.p_pow[a] if model.still_depth > 0.0 else 0.0)
    return rho_a, m, m / rho_a, p / (rho_a * rho_a), model.nu0 + rows.nu_t[a]


@nb.njit(cache=True, inline="always")
def corrected(corr, i, rx, ry, rz, renorm):
    """L r of the fluid row with index i in the sums (renormalised continuity), else r."""
    if not renorm:
        return rx, ry, rz
    l00 = corr[i, 0]
    l01 = corr[i, 1]
    l02 = corr[i, 2]
    l11 = corr[i, 3]
    l12 = corr[i, 4]
    l22 = corr[i, 5]
    return (l00 * rx + l01 * ry + l02 * rz, l01 * rx + l11 * ry + l12 * rz,
            l02 * rx + l12 * ry + l22 * rz)


_PASSES = {}  # this process's force passes, by their switches
# the name by which a force pass's loop over the threads calls its band pass: force_pass_for
# gives each loop globals in which it is that pass's own
band_pass = None


def switches(model):
    """The fields of the Model record that select code in the force pass, as Python values:
    the constants its compiled code is specialised on."""
    return (int(model.dim), int(model.kern), int(model.ddt), bool(model.adami),
            int(model.wall_law), bool(model.strain_in_pass), bool(model.shift_a > 0.0),
            bool(model.renorm))


def force_pass_for(model):
    """The force pass force_pass(rows, cells, model, rates, sums) for the model's switches:
    rates of every owned row from the pairs it is in (records.py: Rows, Cells, Model, Rates,
    Sums), a band of rows for each thread."""
    key = switches(model)
    if key not in _PASSES:
        band = _band_pass_for(*key)
        # The threads' loop reaches its band pass as a global of its own: a closure over
        # the dispatcher would put the dispatcher's pickle, which differs in every process,
        # into the key of Numba's disk cache, and the loop would compile in every process.
        # Its closure over the switches gives each set of switches its own cache entry.
        template = _threads_loop(*key)
        loop = types.FunctionType(template.__code__, dict(globals(), band_pass=band),
                                  template.__name__, None, template.__closure__)
        _PASSES[key] = nb.njit(cache=True, parallel=True)(loop)
    return _PASSES[key]


def _threads_loop(DIM, KERN, DDT, ADAMI, WALL_LAW, STRAIN, SHIFTING, RENORM):
    def force_pass(rows, cells, model, rates, sums):
        (DIM, KERN, DDT, ADAMI, WALL_LAW, STRAIN, SHIFTING, RENORM)  # the closure: the cache key
        for t in nb.prange(sums.bounds.shape[0] - 1):
            band_pass(rows, cells, model, rates, sums, t)

    return force_pass


def _band_pass_for(DIM, KERN, DDT, ADAMI, WALL_LAW, STRAIN, SHIFTING, RENORM):
    """The band pass with these switches (see `switches`) as constants."""
    @nb.njit(cache=True, fastmath=PAIR_MATH)
    def band_pass(rows, cells, model, rates, sums, t):
        """The rates of the rows [lo, hi) of band t. Its walk starts at the first row that can
        be a neighbour of the band: the rows before lo give the band's rows only their side of
        their pairs (in the order of the rows, as the rows in the band do after them), the rows
        of the band both sides, except to the rows after hi, which take their own side in their
        band. Each side of a pair is the same code whichever band walks it, so the results keep
        their bits on any number of bands."""
        x = rows.x
        v = rows.v
        vw = rows.vw
        rho = rows.rho
        mass = rows.mass
        kind = rows.kind
        owned = rows.owned
        cell = cells.cell
        ranges = cells.ranges
        acc = rates.acc
        drho = rates.drho
        shift = rates.shift
        surface = rates.surface
        surface_old = rows.surface  # the free-surface flags of the last evaluation
        rho_pow = rows.rho_pow  # the still water's density over rho0 at each row (still_water.py)
        nu_t_next = rates.nu_t
        wall_acc = rates.wall
        fluid_before = sums.fluid_before
        lo = sums.bounds[t]
        hi = sums.bounds[t + 1]
        base = t * sums.window  # the band's ring
        mask = sums.window - 1
        st = sums.strain
        grad = sums.grad
        wsum = sums.wall
        corr = sums.corr
        dim = DIM
        h = model.h
        kern = KERN
        sig = model.sig
        nu0 = model.nu0
        c0 = model.c0
        rho0 = model.rho0
        b = model.b
        gamma = model.gamma
        gx = model.gx
        gy = model.gy
        gz = model.gz
        ddt = DDT
        adami = ADAMI
        wall_law = WALL_LAW
        strain = STRAIN
        still_depth = model.still_depth
        g_up = gz if dim == 3 else gy  # gravity along the last axis (z in 3-D, y in 2-D)
        # Fourtakas' hydrostatic difference from the still water's profile where it is known
        still_ddt = ddt == DDT_FOURTAKAS and still_depth > 0.0
        rs_a = 0.0
        r2max = 4.0 * h * h
        eta2 = 0.01 * h * h
        visc_coeff = 2.0 * (dim + 2)
        ddt_coeff = 2.0 * model.delta * h * c0
        renorm = RENORM
        shift_a = model.shift_a
        shift_u = model.shift_u
        shifting = SHIFTING
        wall_sample = model.wall_sample
        share = rows.share
        dx = model.dx
        mixing_depth = model.mixing_depth
        lc2 = (model.cs * h) * (model.cs * h)
        for a in range(lo, hi):
            # each row's rates start from its body forces
            acc[a, 0] = 0.0
            acc[a, 1] = 0.0
            acc[a, 2] = 0.0
            drho[a] = 0.0
            wall_acc[a, 0] = 0.0
            wall_acc[a, 1] = 0.0
            wall_acc[a, 2] = 0.0
            if kind[a] != FLUID:
                continue
            i = fluid_before[a]
            ax = gx + model.fx
            ay = gy + model.fy
            az = gz + model.fz
            if still_depth > 0.0 and x[a, dim - 1] < still_depth:
                # the still water's pressure gradient, exactly: -(1/rho) d p_s / dz
                rs = still_density_at(rho0, rho_pow[a])
                if dim == 3:
                    az -= rs / rho[a] * g_up
                else:
                    ay -= rs / rho[a] * g_up
            acc[a, 0] = ax
            acc[a, 1] = ay
            acc[a, 2] = az
            if renorm:
                l00, l01, l02, l11, l12, l22 = correction_matrix(x, rho, mass, ranges, cell[a], a, h,
                                                                 kern, sig, dim)
                corr[i, 0] = l00
                corr[i, 1] = l01
                corr[i, 2] = l02
                corr[i, 3] = l11
                corr[i, 4] = l12
                corr[i, 5] = l22
        for a in range(sums.starts[t], hi):
            c = cell[a]
            fluid_a = kind[a] == FLUID
            own = a >= lo  # a row of the band (its side of its pairs is taken here)
            first = a + 1 if own else lo
            if not fluid_a:
                wet = 0
                for k in range(9):
                    j0 = max(ranges[c, k, 0], first)
                    j1 = ranges[c, k, 1] if own else min(ranges[c, k, 1], hi)
                    if j1 > j0:
                        wet += fluid_before[j1] - fluid_before[j0]
                if wet == 0:
                    continue
            ia = fluid_before[a]
            sa = base + (ia & mask)  # the row's slot in the band's rings
            rho_a, ma, va, pa_rho2, nu_a = row_state(rows, a, model)
            if still_ddt:
                rs_a = still_density_at(rho0, rho_pow[a])
            # row a's sums so far (from the rows before it), carried on in registers
            ax = acc[a, 0] if own else 0.0
            ay = acc[a, 1] if own else 0.0
            az = acc[a, 2] if own else 0.0
            dr = drho[a] if own else 0.0
            s_a = strain_row(st, sa) if strain and fluid_a and own else STRAIN_ZERO
            for k in range(9):
                j1 = ranges[c, k, 1] if own else min(ranges[c, k, 1], hi)
                for j in range(max(ranges[c, k, 0], first), j1):
                    fluid_b = kind[j] == FLUID
                    if not (fluid_a or fluid_b) or not (owned[a] or owned[j]):
                        continue
                    rx, ry, rz, r2 = separation(x, a, j)
                    if r2 >= r2max or r2 == 0.0:
                        continue
                    other = j < hi  # j's side is taken here too
                    r = math.sqrt(r2)
                    dwv = dw(r, h, kern, sig)
                    dw_r = dwv / r
                    ib = fluid_before[j]
                    sb = base + (ib & mask)
                    rho_b, mb, vb, pb_rho2, nu_b = row_state(rows, j, model)
                    if not (fluid_a and fluid_b):
                        # a fluid row f and a wall row w, r = x_f - x_w: the fluid's terms (the
                        # wall's too with dynamic boundaries)
                        if fluid_a:
                            f, w, i, si, sx, sy, sz = a, j, ia, sa, rx, ry, rz
                            rho_f, pf_rho2, nu_f, m_f = rho_a, pa_rho2, nu_a, ma
                            rho_w, pw_rho2, nu_w, mw, vol_w = rho_b, pb_rho2, nu_b, mb, vb
                            take_f, take_w = own, other
                        else:
                            f, w, i, si, sx, sy, sz = j, a, ib, sb, -rx, -ry, -rz
                            rho_f, pf_rho2, nu_f, m_f = rho_b, pb_rho2, nu_b, mb
                            rho_w, pw_rho2, nu_w, mw, vol_w = rho_a, pa_rho2, nu_a, ma, va
                            take_f, take_w = other, own
                        if take_w and not adami:
                            d_w = divergence_term(m_f, v[w, 0] - v[f, 0], v[w, 1] - v[f, 1],
                                                  v[w, 2] - v[f, 2], -sx, -sy, -sz, dw_r)
                            if fluid_a:
                                drho[w] += d_w
                            else:
                                dr += d_w
                        if not take_f:
                            continue
                        cx, cy, cz = corrected(corr, i, sx, sy, sz, renorm)
                        d_f = divergence_term(mw, v[f, 0] - v[w, 0], v[f, 1] - v[w, 1],
                                              v[f, 2] - v[w, 2], cx, cy, cz, dw_r)
                        fac = pressure_factor(mw, pf_rho2, pw_rho2, dw_r)
                        ubx, uby, ubz = seen_velocity(v, vw, w, adami)
                        ux = v[f, 0] - ubx
                        uy = v[f, 1] - uby
                        uz = v[f, 2] - ubz
                        udotr = ux * sx + uy * sy + uz * sz
                        if wall_law:
                            # grad psi, the solid fraction's gradient (the wall normal), and the
                            # wetted area shared out to the fluid row; the log law sets the
                            # wall stress after the sweep
                            wsum[si, 0] += vol_w * dw_r * sx
                            wsum[si, 1] += vol_w * dw_r * sy
                            wsum[si, 2] += vol_w * dw_r * sz
                            wsum[si, 3] = min(wsum[si, 3], r)
                            if share[w] > 0.0:
                                wsum[si, 7] += share[w] * w_kernel(r, h, kern, sig)
                            if wall_law == WALL_LAW_NORMAL_VISCOSITY:
                                # the wall's viscous force, of which only its wall-normal part is
                                # kept (after the sweep, once the normal is known)
                                fv = viscous_factor(mw, visc_coeff, nu_f, nu_w, rho_f, rho_w, udotr,
                                                    r2, eta2, dw_r)
                                wsum[si, 4] += fv * sx
                                wsum[si, 5] += fv * sy
                                wsum[si, 6] += fv * sz
                        else:
                            fac += viscous_factor(mw, visc_coeff, nu_f, nu_w, rho_f, rho_w, udotr,
                                                  r2, eta2, dw_r)
                        see_strain = strain and not wall_law
                        f_s = vol_w * dw_r
                        if fluid_a:
                            dr += d_f
                            ax += fac * sx
                            ay += fac * sy
                            az += fac * sz
                            if see_strain:
                                s_a = strain_add(s_a, f_s, strain_products(ux, uy, uz, sx, sy, sz))
                        else:
                            drho[f] += d_f
                            acc[f, 0] += fac * sx
                            acc[f, 1] += fac * sy
                            acc[f, 2] += fac * sz
                            if see_strain:
                                strain_scatter(st, si, f_s, strain_products(ux, uy, uz, sx, sy, sz))
                        wall_acc[f, 0] += fac * sx
                        wall_acc[f, 1] += fac * sy
                        wall_acc[f, 2] += fac * sz
                        if shifting:
                            gradient_add(grad, si, vol_w * dw_r, sx, sy, sz, r2)
                        continue
                    # two fluid particles: what is the same from both sides once (r_ba = -r_ab,
                    # u_ba = -u_ab exactly), then each side's terms
                    ux = v[a, 0] - v[j, 0]
                    uy = v[a, 1] - v[j, 1]
                    uz = v[a, 2] - v[j, 2]
                    udotr = ux * rx + uy * ry + uz * rz
                    div = udotr * dw_r
                    force = (pair_viscosity(visc_coeff, nu_a, nu_b, rho_a, rho_b, udotr, r2, eta2,
                                            dw_r) - pair_pressure(pa_rho2, pb_rho2, dw_r))
                    if ddt != DDT_NONE:
                        k_ddt = diffusion_factor(ddt_coeff, r2, eta2, dw_r)
                        if still_ddt:
                            psi_ab = (rho_a - rho_b) - (rs_a - still_density_at(rho0, rho_pow[j]))
                            psi_ba = -psi_ab
                        else:
                            psi_ab, psi_ba = density_differences(ddt, rho_a, rho_b,
                                                                 gx * rx + gy * ry + gz * rz,
                                                                 rho0, b, gamma)
                    if own:
                        if renorm:
                            cx, cy, cz = corrected(corr, ia, rx, ry, rz, renorm)
                            dr += divergence_term(mb, ux, uy, uz, cx, cy, cz, dw_r)
                        else:
                            dr += mb * div
                        if ddt != DDT_NONE:
                            dr += vb * psi_ab * k_ddt
                        fac = mb * force
                        ax += fac * rx
                        ay += fac * ry
                        az += fac * rz
                        if strain:
                            s_a = strain_add(s_a, vb * dw_r, strain_products(ux, uy, uz, rx, ry, rz))
                        if shifting:
                            gradient_add(grad, sa, vb * dw_r, rx, ry, rz, r2)
                            if surface_old[j]:
                                surface_add(grad, sa, vb * dw_r, rx, ry, rz)
                    if other:
                        if renorm:
                            cx, cy, cz = corrected(corr, ib, -rx, -ry, -rz, renorm)
                            drho[j] += divergence_term(ma, -ux, -uy, -uz, cx, cy, cz, dw_r)
                        else:
                            drho[j] += ma * div
                        if ddt != DDT_NONE:
                            drho[j] += va * psi_ba * k_ddt
                        fac_b = ma * force
                        acc[j, 0] += fac_b * -rx
                        acc[j, 1] += fac_b * -ry
                        acc[j, 2] += fac_b * -rz
                        if strain:
                            strain_scatter(st, sb, va * dw_r, strain_products(ux, uy, uz, rx, ry, rz))
                        if shifting:
                            gradient_add(grad, sb, va * dw_r, -rx, -ry, -rz, r2)
                            if surface_old[a]:
                                surface_add(grad, sb, va * dw_r, -rx, -ry, -rz)
            if not own:
                continue
            acc[a, 0] = ax
            acc[a, 1] = ay
            acc[a, 2] = az
            drho[a] = dr
            if not fluid_a:
                continue
            if owned[a]:
                # what needs all of the row's pairs: the wall function's stress, nu_T of the strain
                # sums, the shifting rate
                if wall_law and wsum[sa, 3] < 1e30:
                    gp0 = wsum[sa, 0]
                    gp1 = wsum[sa, 1]
                    gp2 = wsum[sa, 2]
                    sampled = False
                    if wall_sample > 0.0:
                        # the seed's point M, wall_sample further from the wall (wall_function.py)
                        axis, side = normal_axis(gp0, gp1, gp2)
                        if axis != model.slab_axis:
                            us0, us1, us2, sampled, y_m = sampled_velocity(
                                rows, cells, dim, a, axis, side, wall_sample,
                                wall_distance(wsum[sa, 3], 0.5 * dx), h, kern, sig)
                    if sampled:
                        fx, fy, fz = sampled_shear(us0, us1, us2, axis, wsum[sa, 7], y_m, nu0)
                    else:
                        fx, fy, fz = wall_shear(v[a, 0], v[a, 1], v[a, 2], gp0, gp1, gp2,
                                                wsum[sa, 7], wsum[sa, 3], 0.5 * dx, nu0)
                    nx, ny, nz = normal_part(wsum[sa, 4], wsum[sa, 5], wsum[sa, 6], gp0, gp1, gp2)
                    acc[a, 0] += fx + nx
                    acc[a, 1] += fy + ny
                    acc[a, 2] += fz + nz
                    wall_acc[a, 0] += fx + nx
                    wall_acc[a, 1] += fy + ny
                    wall_acc[a, 2] += fz + nz
                if strain:
                    nu_t_next[a] = smagorinsky(s_a, dim,
                                               length_squared(lc2, x[a, dim - 1], mixing_depth))
                if shifting and grad[sa, 3] > surface_threshold(dim):
                    speed = max(math.sqrt(v[a, 0] ** 2 + v[a, 1] ** 2 + v[a, 2] ** 2), shift_u)
                    s0, s1, s2 = shift_velocity(grad, sa, -shift_a * h * speed)
                    shift[a, 0] = s0
                    shift[a, 1] = s1
                    shift[a, 2] = s2
                    surface[a] = 0
                else:
                    shift[a, 0] = 0.0
                    shift[a, 1] = 0.0
                    shift[a, 2] = 0.0
                    if shifting:
                        surface[a] = 1
            # the slot is free for the fluid row a window after this one
            if strain:
                for q in range(15):
                    st[sa, q] = 0.0
            if shifting:
                for q in range(7):
                    grad[sa, q] = 0.0
            if wall_law:
                for q in range(8):
                    wsum[sa, q] = 0.0
                wsum[sa, 3] = 1e30
        for a in range(lo, hi):
            if owned[a] and kind[a] != FLUID:
                if strain:
                    nu_t_next[a] = 0.0
                shift[a, 0] = 0.0
                shift[a, 1] = 0.0
                shift[a, 2] = 0.0
                if shifting:
                    surface[a] = 0

    return band_pass
