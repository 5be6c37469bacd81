"""The still water's pressure and density over a flat bed (Physics.still_depth = H > 0).

Hydrostatic equilibrium of the Tait EOS (eos.py), dp/dd = rho(p) |g| at depth d = H - z
below the surface (z the last axis), p = 0 at the surface:

    (1 + p_s / B)^(1 - 1/gamma) = q,      q = 1 + (1 - 1/gamma) rho0 |g| d / B
    p_s = B (q^(gamma/(gamma-1)) - 1),     rho_s = rho0 q^(1/(gamma-1))

(B = rho0 c0^2 / gamma), so that rho_s is the EOS's density at p_s and dp_s/dd = rho_s |g|
exactly. Above the surface p_s = 0 and rho_s = rho0.

Where it enters (the channel, cases/channel.py): the momentum equation's pressure term sees
p - p_s and the still water's pressure gradient acts exactly, -(1/rho) grad p_s =
-(rho_s / rho) g (momentum.py, forces.py); the density diffusion's hydrostatic difference is
rho_s(z_a) - rho_s(z_b) (continuity.py); the generalised walls extrapolate the fluid's
departure from the still water, not its whole pressure (walls.py); the fluid starts from
rho_s. The still water is then an equilibrium of the discrete equations, not only of the
continuum's: the density diffusion's rate, the pressure term and the walls' push are zero on
the starting lattice to round-off (tests/unit/test_still_water.py). Before, with
p_s = rho0 |g| d, the DualSPHysics form of the hydrostatic difference and the walls' linear
extrapolation (the bed's first wall row 0.77 Pa over p_s), the first fluid layer gained
5.745 kg/m^3/s of density at the start, the
near-bed layers rose off the bed at 0.008 dx/s and the wall function's stress fell with its
share (docs/validation/channel.md, "The still water's equilibrium").

The passes take the powers of q of every row from Rows.p_pow and Rows.rho_pow
(`with_still_water`: once a row per evaluation, instead of two powers once a pair).

Units: z, depth in m; rho0, rho_s in kg/m^3; g_up the gravity's component along the last
axis (m/s^2, negative); b = B in Pa; p_s in Pa.
"""

import numba as nb
import numpy as np

from . import PAIR_MATH


@nb.njit(cache=True, inline="always")
def _q(z, depth, rho0, g_up, b, gamma):
    """q = 1 + (1 - 1/gamma) rho0 |g| (depth - z) / B below the surface, 1 above."""
    if depth <= 0.0 or z >= depth:
        return 1.0
    return 1.0 - (1.0 - 1.0 / gamma) * rho0 * g_up * (depth - z) / b


@nb.njit(cache=True, fastmath=PAIR_MATH)
def still_rows(x, dim, depth, rho0, g_up, b, gamma, p_pow, rho_pow):
    """q^(gamma/(gamma-1)) and q^(1/(gamma-1)) at every row's height x[:, dim - 1] (m), into
    p_pow and rho_pow: the powers of p_s and rho_s, once a row."""
    for r in range(x.shape[0]):
        q = _q(x[r, dim - 1], depth, rho0, g_up, b, gamma)
        p_pow[r] = q ** (gamma / (gamma - 1.0))
        rho_pow[r] = q ** (1.0 / (gamma - 1.0))


@nb.njit(cache=True, inline="always")
def still_pressure_at(z, depth, b, p_pow):
    """p_s (Pa) at height z (m) from the row's q^(gamma/(gamma-1)) (still_rows)."""
    if depth <= 0.0 or z >= depth:
        return 0.0
    return b * (p_pow - 1.0)


@nb.njit(cache=True, inline="always")
def still_density_at(rho0, rho_pow):
    """rho_s (kg/m^3) from the row's q^(1/(gamma-1)) (still_rows)."""
    return rho0 * rho_pow


@nb.njit(cache=True, inline="always")
def still_pressure(z, depth, rho0, g_up, b, gamma):
    """p_s (Pa) at height z (m); 0 above the surface and when depth <= 0."""
    q = _q(z, depth, rho0, g_up, b, gamma)
    return still_pressure_at(z, depth, b, q ** (gamma / (gamma - 1.0)))


@nb.njit(cache=True, inline="always")
def still_density(z, depth, rho0, g_up, b, gamma):
    """rho_s (kg/m^3) at height z (m): the EOS's density at p_s; rho0 above the surface."""
    return still_density_at(rho0, _q(z, depth, rho0, g_up, b, gamma) ** (1.0 / (gamma - 1.0)))


def with_still_water(rows, model):
    """The Rows record with the still water's powers of every row (records.py: p_pow,
    rho_pow) where the model subtracts a still water (model.still_depth > 0); unchanged
    otherwise or when they are already there."""
    n = len(rows.x)
    if model.still_depth <= 0.0 or len(rows.p_pow) == n:
        return rows
    p_pow, rho_pow = np.empty(n), np.empty(n)
    g_up = model.gz if model.dim == 3 else model.gy
    still_rows(rows.x, model.dim, model.still_depth, model.rho0, g_up, model.b, model.gamma,
               p_pow, rho_pow)
    return rows._replace(p_pow=p_pow, rho_pow=rho_pow)
