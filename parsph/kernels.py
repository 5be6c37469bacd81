"""Smoothing kernels W(r, h) and their radial derivatives dW/dr, as pure numba functions.

Both kernels have compact support of radius 2h.

- Wendland C2 (Wendland 1995; normalisation as in Dehnen & Aly 2012, with q = r/h on [0, 2]):
  W = sigma (1 - q/2)^4 (2q + 1), sigma = 7 / (4 pi h^2) in 2-D, 21 / (16 pi h^3) in 3-D.
- Cubic spline (Monaghan & Lattanzio 1985):
  W = sigma (1 - 3/2 q^2 + 3/4 q^3) for q < 1, sigma/4 (2 - q)^3 for 1 <= q < 2,
  sigma = 10 / (7 pi h^2) in 2-D, 1 / (pi h^3) in 3-D.

Units: r and h in m; W in m^-d; dW/dr in m^-(d+1).
"""

import math

import numba as nb

WENDLAND = 0
CUBIC = 1
NAMES = {"wendland": WENDLAND, "cubic": CUBIC}
SUPPORT = 2.0  # kernel support radius in units of h, for both kernels


@nb.njit(cache=True, inline="always")
def sigma(kind, dim, h):
    """Normalisation constant of kernel `kind` in `dim` (2 or 3) dimensions (m^-d)."""
    if kind == WENDLAND:
        if dim == 2:
            return 7.0 / (4.0 * math.pi * h * h)
        return 21.0 / (16.0 * math.pi * h * h * h)
    if dim == 2:
        return 10.0 / (7.0 * math.pi * h * h)
    return 1.0 / (math.pi * h * h * h)


@nb.njit(cache=True, inline="always")
def w(r, h, kind, s):
    """Kernel value at distance r; s = sigma(kind, dim, h)."""
    q = r / h
    if q >= 2.0:
        return 0.0
    if kind == WENDLAND:
        t = 1.0 - 0.5 * q
        return s * t * t * t * t * (2.0 * q + 1.0)
    if q < 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    t = 2.0 - q
    return s * 0.25 * t * t * t


@nb.njit(cache=True, inline="always")
def dw(r, h, kind, s):
    """Radial derivative dW/dr at distance r (<= 0); s = sigma(kind, dim, h)."""
    q = r / h
    if q >= 2.0:
        return 0.0
    if kind == WENDLAND:
        t = 1.0 - 0.5 * q
        return -5.0 * s / h * q * t * t * t
    if q < 1.0:
        return s / h * (-3.0 * q + 2.25 * q * q)
    t = 2.0 - q
    return -0.75 * s / h * t * t
