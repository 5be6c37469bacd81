"""Time integration: kick-drift-kick leapfrog with one force evaluation per step, and the
variable time step of DESIGN.md §1.

With a^n, (drho/dt)^n from the last evaluation:

    x^{n+1} = x^n + dt (u^n + dt/2 a^n) + dt * shift^n          (drift)
    u*      = u^n + dt a^n,   rho* = rho^n + dt (drho/dt)^n        (predictor, evaluated at x^{n+1})
    u^{n+1} = u* + dt/2 (a^{n+1} - a^n)  = u^n + dt/2 (a^n + a^{n+1})
    rho^{n+1} = rho* + dt/2 ((drho/dt)^{n+1} - (drho/dt)^n)

Positions are second order (velocity Verlet); the force sees the predicted velocity and
density, which keeps the viscous and continuity terms second order too. A restart needs
x, u, rho, a, drho/dt, the shift (with its free-surface flags) and dt: the checkpoint holds all
of them.

    dt = CFL min( sqrt(h / max|a|), h / (c0 + max|u|), 0.125 h^2 / max nu )
"""

import math

import numba as nb

from .particles import FLUID


@nb.njit(cache=True, parallel=True)
def drift_predict(rows, last, dt, wall_density):
    """Drift fluid positions and predict u*, rho* (rows: records.Rows) with the rates of the
    last evaluation (last: records.Carried); walls only predict rho* when wall_density
    (dynamic boundaries)."""
    x = rows.x
    v = rows.v
    rho = rows.rho
    kind = rows.kind
    owned = rows.owned
    acc = last.acc
    drho = last.drho
    shift = last.shift
    half = 0.5 * dt
    for a in nb.prange(x.shape[0]):
        if not owned[a]:
            continue
        if kind[a] == FLUID:
            for d in range(3):
                x[a, d] += dt * (v[a, d] + half * acc[a, d]) + dt * shift[a, d]
                v[a, d] += dt * acc[a, d]
            rho[a] += dt * drho[a]
        elif wall_density:
            rho[a] += dt * drho[a]


@nb.njit(cache=True, parallel=True)
def correct(rows, last, new, dt, wall_density, rho0):
    """Finish the step: u, rho at n+1 from the rates of the last evaluation and of this one
    (last, new: records.Carried; new's shift is not used), and store the new rates in
    last. Dynamic-boundary wall density is kept >= rho0 (DualSPHysics' choice: walls push,
    never pull)."""
    v = rows.v
    rho = rows.rho
    kind = rows.kind
    owned = rows.owned
    acc = last.acc
    drho = last.drho
    acc_new = new.acc
    drho_new = new.drho
    half = 0.5 * dt
    for a in nb.prange(v.shape[0]):
        if not owned[a]:
            continue
        if kind[a] == FLUID:
            for d in range(3):
                v[a, d] += half * (acc_new[a, d] - acc[a, d])
                acc[a, d] = acc_new[a, d]
            rho[a] += half * (drho_new[a] - drho[a])
        elif wall_density:
            rho[a] += half * (drho_new[a] - drho[a])
            if rho[a] < rho0:
                rho[a] = rho0
        drho[a] = drho_new[a]


@nb.njit(cache=True)
def rate_maxima(acc, v, nu_t, kind, owned):
    """(max |a|, max |u|, max nu_t) over owned fluid rows, and 1.0 if any is not finite."""
    amax = 0.0
    umax = 0.0
    numax = 0.0
    bad = 0.0
    for a in range(v.shape[0]):
        if not owned[a] or kind[a] != FLUID:
            continue
        am = math.sqrt(acc[a, 0] ** 2 + acc[a, 1] ** 2 + acc[a, 2] ** 2)
        um = math.sqrt(v[a, 0] ** 2 + v[a, 1] ** 2 + v[a, 2] ** 2)
        if not (math.isfinite(am) and math.isfinite(um) and math.isfinite(nu_t[a])):
            bad = 1.0
            continue
        amax = max(amax, am)
        umax = max(umax, um)
        numax = max(numax, nu_t[a])
    return amax, umax, numax, bad


def time_step(cfl, h, c0, nu0, amax, umax, nutmax):
    """The step limit of DESIGN.md §1 from global maxima (s)."""
    limits = [h / (c0 + umax)]
    if amax > 0.0:
        limits.append(math.sqrt(h / amax))
    nu = nu0 + nutmax
    if nu > 0.0:
        limits.append(0.125 * h * h / nu)
    return cfl * min(limits)
