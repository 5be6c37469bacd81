"""Tait equation of state (Batchelor 1967; Monaghan 1994), gamma = 7 for water.

    p = B ((rho / rho0)^gamma - 1) + p_background,    B = rho0 c0^2 / gamma

Units: rho in kg/m^3, p in Pa, c0 in m/s.
"""

import numba as nb

from ..particles import WALL


@nb.njit(cache=True, inline="always")
def tait_pressure(rho, rho0, b, gamma, pb):
    return b * ((rho / rho0) ** gamma - 1.0) + pb


@nb.njit(cache=True, inline="always")
def tait_density(p, rho0, b, gamma, pb):
    """Inverse of tait_pressure; a pressure below about -B (tension the EOS cannot give) maps to 0.1 rho0."""
    base = (p - pb) / b + 1.0
    if base < 1e-7:
        base = 1e-7
    return rho0 * base ** (1.0 / gamma)


@nb.njit(cache=True, parallel=True)
def pressure_pass(rho, kind, p, rho0, b, gamma, pb, wall_from_eos):
    """p from rho on every row; wall rows only when wall_from_eos (dynamic boundaries)."""
    for a in nb.prange(rho.shape[0]):
        if kind[a] == WALL and not wall_from_eos:
            continue
        p[a] = tait_pressure(rho[a], rho0, b, gamma, pb)
