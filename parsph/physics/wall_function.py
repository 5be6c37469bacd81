"""Wall function from the log law (seed slides; DESIGN.md §1, "Wall function").

With a no-slip wall, the viscous term between fluid and wall particles resolves the wall
shear only if the viscous sublayer is resolved: at dx = 0.01-0.05 m and u ~ 1-4 m/s it is
not (y+ of the first particle ~ 1e3-1e4), and the Smagorinsky viscosity of the unresolved
wall gradient, (Cs h)^2 |S| ~ 1e-3 m^2/s, gives a wall stress some ten times the turbulent
one. The wall function replaces it: the friction velocity u_tau follows from the log law

    U / u_tau = (1/kappa) ln(y u_tau / nu) + C          (y+ = y u_tau / nu >= 11.06)
    U / u_tau = y u_tau / nu                             (viscous sublayer, y+ < 11.06)

with kappa = 0.41, C = 5.2 (DESIGN.md), U the tangential speed of the fluid at a distance y
from the wall, and the wall shear stress rho u_tau^2 is applied against U.

How it enters the force pass (forces.py), for a fluid particle a with wall neighbours w
(walls at rest):
- psi_a = sum_w V_w W_aw is the solid fraction; its gradient points into the wall, so the
  wall normal is n = -grad psi / |grad psi|; u_t = u_a - (u_a . n) n, U = |u_t|;
- y = r_min - dx/2: the wall surface is half a spacing in front of the first wall layer;
- du_a/dt gets -(u_tau^2 s_a) u_t / U, s_a = sum_w share_w W_aw the wall area that the
  particle's wall neighbours w give it over its volume m_a / rho0 (1/m; walls.py: share_w
  = rho0 A_w / max(sum_f m_f W_wf, theta S_1), A_w the area of the wall face that w stands
  for, theta S_1 the sum under which a wall counts as only partly wet), so that the force
  of the stress summed over the fluid is rho0 u_tau^2 times the wetted area on any
  arrangement of the fluid (tests/unit/test_wall_function.py; the
  solid fraction's gradient weights it replaced assumed the lattice's layers and gave the
  disordered water next to a bed 0.75-0.78 of the stress: docs/validation/channel.md,
  "The wall function's area");
- the fluid-wall viscous term is dropped (WALL_LAW_TANGENTIAL), or only its component along
  the wall normal is kept (WALL_LAW_NORMAL_VISCOSITY: the viscous resistance to motion
  towards and away from the wall stays, the tangential stress is the log law's), and walls
  do not enter the strain rate of the Smagorinsky model (turbulence.py).

Where U is sampled (Physics.wall_sample):
- 0, the particle itself: U = |u_t| at y = r_min - dx/2;
- Delta > 0, the seed's friction-velocity estimate ("Friction velocity estimation"): U is
  the tangential part of <u>_M = sum_f V_f u_f W(r_M - r_f) / sum_f V_f W(r_M - r_f), the
  Shepard interpolation of the fluid velocity at the point M a distance Delta further from
  the wall than the particle, r_M = r_a + Delta n, so that M lies at y + Delta = delta +
  Delta from the wall for the first fluid layer (y = delta = dx/2); u_tau solves the log
  law at y + Delta, and the stress acts against the tangential direction of <u>_M. The
  normal n is the coordinate axis nearest to -grad psi (exact for the axis-aligned walls of
  parsph's cases), so that M shares the particle's coordinates along the other axes: along
  the slab axis M would need neighbours beyond the one-cell halo, and there (walls normal
  to the slab axis) the particle's own velocity is used. The log law is solved at the
  neighbours' geometric-mean wall distance y_M = exp(<ln y>_M), their Shepard mean of
  ln y: the Shepard mean of a log-law profile is the law's value there, exactly, whatever
  the arrangement (the bed cuts the lower part of M's kernel, and the profile is concave:
  at M's own height, 1.8 dx for the first layer where y_M = 1.64 dx, u_tau came out 1.2 %
  low; docs/validation/channel.md, "The wall function's own bias"). The seed also gives the edge
  particles the log-law velocity at delta as their wall-side condition; here the stress
  itself is applied (the DESIGN.md route): a wall-side velocity alone transmits only
  (nu + nu_T)(u_a - u_edge)/delta, and near the bed the Smagorinsky nu_T = (Cs h)^2 |S| is
  some twenty times smaller than the mixing-length kappa u_tau y that would carry rho
  u_tau^2 across the first layer.
"""

import math

import numba as nb

from ..kernels import w
from ..neighbours import point_cell
from ..particles import FLUID

# modes of the wall function in the force pass (Physics.wall_law, wall_normal_viscosity)
WALL_LAW_OFF = 0  # no-slip viscous walls
WALL_LAW_TANGENTIAL = 1  # log-law stress, no fluid-wall viscous force
WALL_LAW_NORMAL_VISCOSITY = 2  # log-law stress, and the wall-normal part of the viscous force

KAPPA = 0.41
C_LOG = 5.2
Y_PLUS_SUBLAYER = 11.06  # where u+ = y+ meets the log law for kappa = 0.41, C = 5.2


@nb.njit(cache=True)
def friction_velocity(speed, y, nu):
    """u_tau (m/s) of a tangential speed `speed` (m/s) at distance y (m) from a smooth wall,
    kinematic viscosity nu (m^2/s): Newton's method on the log law, the viscous sublayer
    law below y+ = 11.06."""
    if speed <= 0.0:
        return 0.0
    u_visc = math.sqrt(nu * speed / y)
    if y * u_visc / nu < Y_PLUS_SUBLAYER:
        return u_visc
    u = u_visc
    for _ in range(50):
        log_term = math.log(y * u / nu) / KAPPA + C_LOG
        f = u * log_term - speed
        fp = log_term + 1.0 / KAPPA
        step = f / fp
        u_new = u - step
        if u_new <= 0.5 * u:
            u_new = 0.5 * u
        if abs(u_new - u) <= 1e-12 * u:
            u = u_new
            break
        u = u_new
    return u


@nb.njit(cache=True, inline="always")
def wall_distance(r_min, half_dx):
    """y (m) of a fluid particle whose nearest wall particle is r_min away: the wall face
    lies half a spacing in front of the first wall layer (y at least half_dx / 2)."""
    return max(r_min - half_dx, 0.5 * half_dx)


@nb.njit(cache=True, inline="always")
def log_law_stress(tx, ty, tz, share, y, nu):
    """Acceleration (m/s^2) of the log-law wall stress against the tangential velocity
    (tx, ty, tz) found at the distance y (m) from the wall, on a fluid particle whose share
    of the wetted area is `share` (1/m, s_a of the module docstring)."""
    speed = math.sqrt(tx * tx + ty * ty + tz * tz)
    if speed == 0.0 or share == 0.0:
        return 0.0, 0.0, 0.0
    ut = friction_velocity(speed, y, nu)
    f = -ut * ut * share / speed
    return f * tx, f * ty, f * tz


@nb.njit(cache=True, inline="always")
def wall_shear(vx, vy, vz, gx, gy, gz, share, r_min, half_dx, nu):
    """Acceleration (m/s^2) of the log-law wall stress on a fluid particle of velocity v,
    grad psi = (gx, gy, gz) from its wall neighbours (the wall normal's direction), nearest
    wall particle at r_min; share as in log_law_stress."""
    g = math.sqrt(gx * gx + gy * gy + gz * gz)
    if g == 0.0:
        return 0.0, 0.0, 0.0
    nx = -gx / g
    ny = -gy / g
    nz = -gz / g
    vn = vx * nx + vy * ny + vz * nz
    return log_law_stress(vx - vn * nx, vy - vn * ny, vz - vn * nz, share,
                          wall_distance(r_min, half_dx), nu)


@nb.njit(cache=True, inline="always")
def sampled_shear(ux, uy, uz, axis, share, y, nu):
    """Acceleration (m/s^2) of the log-law wall stress on a fluid particle whose wall normal
    is coordinate axis `axis`, from the velocity (ux, uy, uz) sampled at the distance y (m)
    from the wall (its tangential part: the other two axes); share as in log_law_stress."""
    return log_law_stress(0.0 if axis == 0 else ux, 0.0 if axis == 1 else uy,
                          0.0 if axis == 2 else uz, share, y, nu)


@nb.njit(cache=True, inline="always")
def normal_axis(gx, gy, gz):
    """(axis, side) of the wall normal -grad psi snapped to the nearest coordinate axis:
    side = +1 where the fluid lies towards increasing coordinates."""
    ax, ay, az = abs(gx), abs(gy), abs(gz)
    if ax >= ay and ax >= az:
        return 0, (-1.0 if gx > 0.0 else 1.0)
    if ay >= az:
        return 1, (-1.0 if gy > 0.0 else 1.0)
    return 2, (-1.0 if gz > 0.0 else 1.0)


@nb.njit(cache=True, inline="always")
def local_cell(px, py, pz, cells, dim):
    """The local linear cell index of the point (px, py, pz), -1 outside the rank's cell
    box (cells: records.Cells), by the global grid's rule (neighbours.Grid.coords)."""
    cx, cy, cz = point_cell(px, py, pz, cells.lo, cells.origin, cells.size, dim)
    if not (0 <= cx < cells.dims[0] and 0 <= cy < cells.dims[1] and 0 <= cz < cells.dims[2]):
        return -1
    return cx + cells.dims[0] * (cy + cells.dims[1] * cz)


@nb.njit(cache=True, inline="always")
def sampled_velocity(rows, cells, dim, a, axis, side, height, y_a, h, kern, sig):
    """<u>_M (m/s), the Shepard interpolation of the fluid velocity at r_M = r_a + side *
    height * e_axis, whether M had fluid neighbours in the rank's rows, and the height (m)
    at which to read it: exp(<ln y>_M), the Shepard mean of the neighbours' wall distances
    y_f = y_a + side (x_f - x_a) along the axis (y_a: the particle's own, m; at least y_a / 4,
    for a neighbour that has come closer to the wall than that)."""
    x = rows.x
    v = rows.v
    rho = rows.rho
    mass = rows.mass
    kind = rows.kind
    ranges = cells.ranges
    px = x[a, 0] + (side * height if axis == 0 else 0.0)
    py = x[a, 1] + (side * height if axis == 1 else 0.0)
    pz = x[a, 2] + (side * height if axis == 2 else 0.0)
    c = local_cell(px, py, pz, cells, dim)
    if c < 0:
        return 0.0, 0.0, 0.0, False, 0.0
    r2max = 4.0 * h * h
    sw = 0.0
    sl = 0.0
    su0 = su1 = su2 = 0.0
    for k in range(9):
        for f in range(ranges[c, k, 0], ranges[c, k, 1]):
            if kind[f] != FLUID:
                continue
            rx = px - x[f, 0]
            ry = py - x[f, 1]
            rz = pz - x[f, 2]
            r2 = rx * rx + ry * ry + rz * rz
            if r2 >= r2max:
                continue
            wf = mass[f] / rho[f] * w(math.sqrt(r2), h, kern, sig)
            sw += wf
            su0 += v[f, 0] * wf
            su1 += v[f, 1] * wf
            su2 += v[f, 2] * wf
            sl += wf * math.log(max(y_a + side * (x[f, axis] - x[a, axis]), 0.25 * y_a))
    if sw == 0.0:
        return 0.0, 0.0, 0.0, False, 0.0
    return su0 / sw, su1 / sw, su2 / sw, True, math.exp(sl / sw)


@nb.njit(cache=True, inline="always")
def normal_part(fx, fy, fz, gx, gy, gz):
    """The component of the force (fx, fy, fz) along the wall normal, the direction of
    grad psi = (gx, gy, gz): what the viscous force of the walls keeps when the log law gives
    the tangential stress."""
    g2 = gx * gx + gy * gy + gz * gz
    if g2 == 0.0:
        return 0.0, 0.0, 0.0
    f = (fx * gx + fy * gy + fz * gz) / g2
    return f * gx, f * gy, f * gz


def mode(wall_law, normal_viscosity):
    """The force pass's wall-function mode for the Physics flags."""
    if not wall_law:
        return WALL_LAW_OFF
    return WALL_LAW_NORMAL_VISCOSITY if normal_viscosity else WALL_LAW_TANGENTIAL
