"""The force pass: continuity, momentum and the shifting gradient in one sweep over the
neighbours of every owned particle (terms in continuity.py, momentum.py, shifting.py).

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
"""

import math

import numba as nb

from . import PAIR_MATH
from ..kernels import dw
from ..neighbours import separation
from ..particles import FLUID, WALL
from .continuity import DDT_NONE, diffusion_term, divergence_term
from .correction import correction_matrix
from .momentum import pressure_factor, still_pressure, viscous_factor
from .shifting import surface_threshold
from .turbulence import STRAIN_ZERO, length_squared, smagorinsky, strain_add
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


@nb.njit(cache=True, parallel=True, fastmath=PAIR_MATH)
def force_pass(rows, cells, model, rates):
    """rates of every owned row from its neighbours (records.py: Rows, Cells, Model,
    Rates)."""
    x = rows.x
    v = rows.v
    vw = rows.vw
    rho = rows.rho
    p = rows.p
    mass = rows.mass
    nu_t = rows.nu_t
    kind = rows.kind
    owned = rows.owned
    cell = cells.cell
    ranges = cells.ranges
    acc = rates.acc
    drho = rates.drho
    shift = rates.shift
    nu_t_next = rates.nu_t
    wall_acc = rates.wall
    dim = model.dim
    h = model.h
    kern = model.kern
    sig = model.sig
    nu0 = model.nu0
    c0 = model.c0
    rho0 = model.rho0
    b = model.b
    gamma = model.gamma
    gx = model.gx
    gy = model.gy
    gz = model.gz
    bfx = model.fx
    bfy = model.fy
    bfz = model.fz
    ddt = model.ddt
    delta = model.delta
    adami = model.adami
    wall_law = model.wall_law
    dx = model.dx
    wall_sample = model.wall_sample
    slab_axis = model.slab_axis
    shift_a = model.shift_a
    shift_u = model.shift_u
    renorm = model.renorm
    strain = model.strain_in_pass
    lc2 = (model.cs * h) * (model.cs * h)
    mixing_depth = model.mixing_depth
    still_depth = model.still_depth
    g_up = gz if dim == 3 else gy  # gravity along the last axis (z in 3-D, y in 2-D)
    n = x.shape[0]
    r2max = 4.0 * h * h
    eta2 = 0.01 * h * h
    visc_coeff = 2.0 * (dim + 2)
    ddt_coeff = 2.0 * delta * h * c0
    for a in nb.prange(n):
        if not owned[a]:
            continue
        c = cell[a]
        if kind[a] == WALL:
            acc[a, 0] = 0.0
            acc[a, 1] = 0.0
            acc[a, 2] = 0.0
            shift[a, 0] = 0.0
            shift[a, 1] = 0.0
            shift[a, 2] = 0.0
            dr = 0.0
            if not adami:
                for k in range(9):
                    for f in range(ranges[c, k, 0], ranges[c, k, 1]):
                        if kind[f] != FLUID:
                            continue
                        rx, ry, rz, r2 = separation(x, a, f)
                        if r2 >= r2max:
                            continue
                        r = math.sqrt(r2)
                        dw_r = dw(r, h, kern, sig) / r
                        dr += divergence_term(mass[f], v[a, 0] - v[f, 0], v[a, 1] - v[f, 1],
                                              v[a, 2] - v[f, 2], rx, ry, rz, dw_r)
            drho[a] = dr
            if strain:
                nu_t_next[a] = 0.0
            wall_acc[a, 0] = 0.0
            wall_acc[a, 1] = 0.0
            wall_acc[a, 2] = 0.0
            continue

        rho_a = rho[a]
        pa = p[a] - still_pressure(x[a, dim - 1], still_depth, rho0, g_up)
        pa_rho2 = pa / (rho_a * rho_a)
        nu_a = nu0 + nu_t[a]
        ax = gx + bfx
        ay = gy + bfy
        az = gz + bfz
        if still_depth > 0.0 and x[a, dim - 1] < still_depth:
            # the still water's pressure gradient, exactly: -(1/rho) d p_still / dz
            if dim == 3:
                az -= rho0 / rho_a * g_up
            else:
                ay -= rho0 / rho_a * g_up
        dr = 0.0
        gc0 = gc1 = gc2 = 0.0
        gp0 = gp1 = gp2 = 0.0
        r_wall = 1e30
        wv0 = wv1 = wv2 = 0.0
        wf0 = wf1 = wf2 = 0.0
        divr = 0.0
        st = STRAIN_ZERO
        l00 = l11 = l22 = 1.0
        l01 = l02 = l12 = 0.0
        if renorm:
            l00, l01, l02, l11, l12, l22 = correction_matrix(x, rho, mass, ranges, c, a, h, kern,
                                                             sig, dim)
        for k in range(9):
            for j in range(ranges[c, k, 0], ranges[c, k, 1]):
                rx, ry, rz, r2 = separation(x, a, j)
                if r2 >= r2max or r2 == 0.0:
                    continue
                r = math.sqrt(r2)
                dwv = dw(r, h, kern, sig)
                dw_r = dwv / r
                mb = mass[j]
                rho_b = rho[j]
                vb = mb / rho_b
                wall_b = kind[j] == WALL
                # continuity uses the neighbour's own velocity (prescribed on walls)
                cx = l00 * rx + l01 * ry + l02 * rz
                cy = l01 * rx + l11 * ry + l12 * rz
                cz = l02 * rx + l12 * ry + l22 * rz
                dr += divergence_term(mb, v[a, 0] - v[j, 0], v[a, 1] - v[j, 1],
                                      v[a, 2] - v[j, 2], cx, cy, cz, dw_r)
                if ddt != DDT_NONE and not wall_b:
                    gdotr = gx * rx + gy * ry + gz * rz
                    dr += diffusion_term(ddt, ddt_coeff, vb, rho_a, rho_b, gdotr, r2, eta2,
                                         dw_r, rho0, b, gamma)
                pb = p[j] - still_pressure(x[j, dim - 1], still_depth, rho0, g_up)
                fac = pressure_factor(mb, pa_rho2, pb / (rho_b * rho_b), dw_r)
                if wall_law and wall_b:
                    # grad psi, the solid fraction's gradient; the log law sets the wall stress
                    gp0 += vb * dw_r * rx
                    gp1 += vb * dw_r * ry
                    gp2 += vb * dw_r * rz
                    r_wall = min(r_wall, r)
                    if wall_law == WALL_LAW_NORMAL_VISCOSITY:
                        # the viscous force of the wall, of which only its wall-normal part
                        # is kept (after the loop, once the normal is known)
                        ubx, uby, ubz = seen_velocity(v, vw, j, adami)
                        udotr = ((v[a, 0] - ubx) * rx + (v[a, 1] - uby) * ry
                                 + (v[a, 2] - ubz) * rz)
                        fv = viscous_factor(mb, visc_coeff, nu_a, nu0 + nu_t[j], rho_a, rho_b,
                                            udotr, r2, eta2, dw_r)
                        wv0 += fv * rx
                        wv1 += fv * ry
                        wv2 += fv * rz
                else:
                    ubx, uby, ubz = seen_velocity(v, vw, j, adami and wall_b)
                    ux = v[a, 0] - ubx
                    uy = v[a, 1] - uby
                    uz = v[a, 2] - ubz
                    if strain:
                        # the strain rate sees the same neighbours (walls but with the wall
                        # function) and velocities; -ux = u_b - u_a exactly
                        st = strain_add(st, vb * dwv / r, -ux, -uy, -uz, rx, ry, rz)
                    udotr = ux * rx + uy * ry + uz * rz
                    fac += viscous_factor(mb, visc_coeff, nu_a, nu0 + nu_t[j], rho_a, rho_b,
                                          udotr, r2, eta2, dw_r)
                ax += fac * rx
                ay += fac * ry
                az += fac * rz
                if wall_b:
                    wf0 += fac * rx
                    wf1 += fac * ry
                    wf2 += fac * rz
                gc0 += vb * dw_r * rx
                gc1 += vb * dw_r * ry
                gc2 += vb * dw_r * rz
                divr -= vb * dw_r * r2
        if wall_law and r_wall < 1e30:
            sampled = False
            if wall_sample > 0.0:
                # the seed's point M, wall_sample further from the wall (wall_function.py)
                axis, side = normal_axis(gp0, gp1, gp2)
                if axis != slab_axis:
                    us0, us1, us2, sampled = sampled_velocity(rows, cells, dim, a, axis, side,
                                                              wall_sample, h, kern, sig)
            if sampled:
                y_m = wall_distance(r_wall, 0.5 * dx) + wall_sample
                fx, fy, fz = sampled_shear(us0, us1, us2, axis,
                                           math.sqrt(gp0 * gp0 + gp1 * gp1 + gp2 * gp2), y_m, nu0)
            else:
                fx, fy, fz = wall_shear(v[a, 0], v[a, 1], v[a, 2], gp0, gp1, gp2, r_wall,
                                        0.5 * dx, nu0)
            nx, ny, nz = normal_part(wv0, wv1, wv2, gp0, gp1, gp2)
            ax += fx + nx
            ay += fy + ny
            az += fz + nz
            wf0 += fx + nx
            wf1 += fy + ny
            wf2 += fz + nz
        wall_acc[a, 0] = wf0
        wall_acc[a, 1] = wf1
        wall_acc[a, 2] = wf2
        acc[a, 0] = ax
        acc[a, 1] = ay
        acc[a, 2] = az
        drho[a] = dr
        if strain:
            nu_t_next[a] = smagorinsky(st, dim, length_squared(lc2, x[a, dim - 1], mixing_depth))
        if shift_a > 0.0 and divr > surface_threshold(dim):
            speed = max(math.sqrt(v[a, 0] ** 2 + v[a, 1] ** 2 + v[a, 2] ** 2), shift_u)
            coeff = -shift_a * h * speed
            shift[a, 0] = coeff * gc0
            shift[a, 1] = coeff * gc1
            shift[a, 2] = coeff * gc2
        else:
            shift[a, 0] = 0.0
            shift[a, 1] = 0.0
            shift[a, 2] = 0.0
