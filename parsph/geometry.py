"""Particle generation on regular lattices, for the files in cases/ (numpy only)."""

import numpy as np


def lattice(lo, hi, dx, dim):
    """Points of a cell-centred lattice of spacing dx filling the box [lo, hi] (m), as an
    (n, 3) array ordered x fastest; in 2-D the third coordinate is 0."""
    axes = []
    for ax in range(dim):
        n = int(np.floor((hi[ax] - lo[ax]) / dx + 1e-9))
        axes.append(lo[ax] + dx * (np.arange(n) + 0.5))
    if dim == 2:
        axes.append(np.zeros(1))
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def inside(points, lo, hi, dim):
    """Mask of points within the box [lo, hi] along the first dim axes."""
    m = np.ones(len(points), dtype=bool)
    for ax in range(dim):
        m &= (points[:, ax] > lo[ax]) & (points[:, ax] < hi[ax])
    return m


def wall_layers(inner_lo, inner_hi, dx, layers, dim, closed=None):
    """Boundary particles `layers` deep around the box [inner_lo, inner_hi], on the lattice of
    the fluid (so that wall and fluid particles are dx apart across the wall). `closed` is a
    per-axis pair (low side, high side) of booleans; an open side (e.g. the top of a tank,
    or a periodic axis) gets no wall."""
    closed = closed or [(True, True)] * dim
    lo = np.array(inner_lo, dtype=float)
    hi = np.array(inner_hi, dtype=float)
    outer_lo, outer_hi = lo.copy(), hi.copy()
    for ax in range(dim):
        if closed[ax][0]:
            outer_lo[ax] -= layers * dx
        if closed[ax][1]:
            outer_hi[ax] += layers * dx
    pts = lattice(outer_lo, outer_hi, dx, dim)
    return pts[~inside(pts, lo - 1e-12, hi + 1e-12, dim)]


def hydrostatic_density(depth, rho0, c0, gamma, g):
    """Density (kg/m^3) of the Tait EOS that balances p = rho0 g depth (depth in m below the
    free surface)."""
    b = rho0 * c0 * c0 / gamma
    return rho0 * (1.0 + rho0 * g * np.asarray(depth) / b) ** (1.0 / gamma)
