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
- du_a/dt gets -(u_tau^2 |grad psi_a| / PSI_DEPTH) u_t / U: across the fluid next to a
  flat wall, sum over the layers of |grad psi| dx equals PSI_DEPTH, so the force per unit
  wall area sums to rho u_tau^2 (measured in tests/unit/test_wall_function.py);
- the fluid-wall viscous term is dropped (WALL_LAW_TANGENTIAL), or only its component along
  the wall normal is kept (WALL_LAW_NORMAL_VISCOSITY: the viscous resistance to motion
  towards and away from the wall stays, the tangential stress is the log law's), and walls
  do not enter the strain rate of the Smagorinsky model (turbulence.py).

This samples U at the fluid particle itself rather than at a fixed distance Delta + delta;
the distance enters only through the logarithm.
"""

import math

import numba as nb

# modes of the wall function in the force pass (Physics.wall_law, wall_normal_viscosity)
WALL_LAW_OFF = 0  # no-slip viscous walls
WALL_LAW_TANGENTIAL = 1  # log-law stress, no fluid-wall viscous force
WALL_LAW_NORMAL_VISCOSITY = 2  # log-law stress, and the wall-normal part of the viscous force

KAPPA = 0.41
C_LOG = 5.2
Y_PLUS_SUBLAYER = 11.06  # where u+ = y+ meets the log law for kappa = 0.41, C = 5.2
PSI_DEPTH = 0.5  # integral of |d psi/dn| over the fluid side of a flat wall (psi = 1/2 at the face)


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
def wall_shear(vx, vy, vz, gx, gy, gz, r_min, half_dx, nu):
    """Acceleration (m/s^2) of the log-law wall stress on a fluid particle of velocity v,
    grad psi = (gx, gy, gz) from its wall neighbours, nearest wall particle at r_min."""
    g = math.sqrt(gx * gx + gy * gy + gz * gz)
    if g == 0.0:
        return 0.0, 0.0, 0.0
    nx = -gx / g
    ny = -gy / g
    nz = -gz / g
    vn = vx * nx + vy * ny + vz * nz
    tx = vx - vn * nx
    ty = vy - vn * ny
    tz = vz - vn * nz
    speed = math.sqrt(tx * tx + ty * ty + tz * tz)
    if speed == 0.0:
        return 0.0, 0.0, 0.0
    y = max(r_min - half_dx, 0.5 * half_dx)
    ut = friction_velocity(speed, y, nu)
    f = -ut * ut * g / PSI_DEPTH / speed
    return f * tx, f * ty, f * tz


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
