"""Particle generation on regular lattices, for the files in cases/ (numpy only).

Every generator returns `Points`: positions and a unique, deterministic index of every
point in the generator's full lattice. With a `region` (the slab a rank is about to own,
given by the set-up code, never by the case) only the points inside it are made, so that a
rank's memory at start-up is N/P, and their indices are the same as in the full set.
`combine` turns several blocks into one set with globally unique ids.

Wall blocks also give each particle the area (m^2, a length in 2-D) of the wetted wall face
that it stands for (`Points.area`, `areas`): a lattice cell's face for a particle in the
row next to a face the fluid sees, the sum of its faces on an edge or a corner of a solid,
0 deeper in the wall and in a tank's concave corners. The wall function shares each wall
particle's area out over its fluid neighbours (parsph/physics/walls.py), so that the stress
rho u_tau^2 acts on the wetted area exactly, whatever the fluid's arrangement.
"""

from dataclasses import dataclass

import numpy as np

from .particles import FLUID, WALL


@dataclass
class Points:
    """Positions x (n, 3), index within the block's full lattice, size of that index space,
    particle kind, the lattice spacing per axis (m; 0 beyond the block's dimensions) and the
    wetted wall area of every point (m^2, m in 2-D; None: none, as for fluid)."""

    x: np.ndarray
    index: np.ndarray
    size: int
    kind: int = FLUID
    spacing: tuple = (0.0, 0.0, 0.0)
    area: np.ndarray = None

    def volume(self, dim):
        """Volume (m^3, or area in 2-D) of one lattice cell: the particle's share."""
        return float(np.prod(self.spacing[:dim]))


@dataclass
class Region:
    """Points whose global cell coordinate along `axis` lies in [lo, hi) on `grid`."""

    grid: object
    axis: int
    lo: int
    hi: int

    def mask(self, coord):
        """Mask of coordinates (m) along the axis that fall inside the region."""
        c = np.floor((coord - self.grid.origin[self.axis]) / self.grid.size[self.axis])
        return (c >= self.lo) & (c < self.hi)


def _product(axes, dim, region, kind, spacing=(0.0, 0.0, 0.0)):
    """Points of the product of per-axis coordinate arrays, x fastest, within region."""
    axes = list(axes) + [np.zeros(1)] * (3 - len(axes))
    shape = [len(a) for a in axes]
    size = int(np.prod(shape))
    keep = [np.arange(n) for n in shape]
    if region is not None and region.axis < dim:
        keep[region.axis] = np.flatnonzero(region.mask(axes[region.axis]))
    k, j, i = np.meshgrid(keep[2], keep[1], keep[0], indexing="ij")
    i, j, k = i.ravel(), j.ravel(), k.ravel()
    x = np.column_stack([axes[0][i], axes[1][j], axes[2][k]])
    index = (i + shape[0] * (j + shape[1] * k)).astype(np.int64)
    return Points(x, index, size, kind, tuple(spacing))


def fitted(length, dx):
    """(count, spacing) of a row of cells that fills `length` (m) exactly with a spacing as
    close to dx as a whole count allows: round(length / dx) cells (at least one), so the
    spacing is within dx / (2 count) of dx."""
    n = max(1, int(round(length / dx)))
    return n, length / n


def lattice(lo, hi, dx, dim, region=None, kind=FLUID, wetted=None):
    """Cell-centred lattice filling the box [lo, hi] (m) exactly: along each axis the
    spacing is dx stretched to fit (`fitted`), so the outer particles sit half a spacing
    inside every face and the cells' volume sums to the box's (Points.volume gives a
    particle's share). In 2-D z = 0. For a solid block (kind WALL), `wetted` is a per-axis
    pair (low face, high face) of the faces the fluid sees (default: all): the particles
    of the outer row under a wetted face carry its cells' area (Points.area)."""
    axes = []
    spacing = [0.0, 0.0, 0.0]
    for ax in range(dim):
        n, step = fitted(hi[ax] - lo[ax], dx)
        axes.append(lo[ax] + step * (np.arange(n) + 0.5))
        spacing[ax] = step
    pts = _product(axes, dim, region, kind, spacing)
    if kind == WALL:
        wetted = wetted or [(True, True)] * dim
        face = [np.zeros(len(a), dtype=np.int8) for a in axes]
        for ax in range(dim):
            face[ax][0] -= wetted[ax][0]
            face[ax][-1] += 2 * wetted[ax][1]
        pts.area = _face_areas(pts.index, axes, face, spacing, dim)
    return pts


def _coords(index, axes, dim):
    """Per-axis row numbers of the points with these indices in _product's lattice."""
    coords = []
    rest = np.asarray(index, dtype=np.int64)
    for ax in range(3):
        n = len(axes[ax]) if ax < dim else 1
        coords.append(rest % n)
        rest = rest // n
    return coords


def _face_areas(index, axes, face, steps, dim):
    """Wetted area (m^2; m in 2-D) of the points with these lattice indices on the product
    of the per-axis coordinates `axes`: face[ax][i] is -1 where row i along ax lies under a
    wetted low face, 2 under a wetted high face, 1 under both (a block one row thick), 0
    elsewhere; a point under a face carries its cell's area in that face, the product of the
    steps along the other axes, and an edge or a corner point the sum over its faces."""
    coords = _coords(index, axes, dim)
    area = np.zeros(len(coords[0]))
    for ax in range(dim):
        cell = float(np.prod([steps[b] for b in range(dim) if b != ax]))
        tag = face[ax][coords[ax]]
        area += cell * ((tag == -1) + (tag == 2) + 2 * (tag == 1))
    return area


def inside(points, lo, hi, dim):
    """Mask of points strictly within the box [lo, hi] along the first dim axes."""
    m = np.ones(len(points), dtype=bool)
    for ax in range(dim):
        m &= (points[:, ax] > lo[ax]) & (points[:, ax] < hi[ax])
    return m


def wall_layers(inner_lo, inner_hi, dx, layers, dim, closed=None, region=None):
    """Boundary particles `layers` deep around the box [inner_lo, inner_hi]: along each axis
    they sit at dx/2, 3dx/2, ... outside the inner faces, and between the faces on a lattice
    whose spacing is dx stretched to fit the box exactly, so that fluid and wall particles
    are about dx apart across every wall. `closed` is a per-axis pair (low side, high side);
    an open side (the top of a tank, a periodic axis) gets no wall. Their volume is taken as
    dx^dim (Points.spacing is the nominal dx); the first layer under each closed face
    carries the area of the face's cells (Points.area; the layers' corners none)."""
    closed = closed or [(True, True)] * dim
    axes = []
    steps = []
    # along each axis: where the face's own rows are (0), and the first wall layer under a
    # closed low (-1) or high (2) face, so that a point under a face and beside its rows
    # carries that face's area
    face = []
    for ax in range(dim):
        lo, hi = float(inner_lo[ax]), float(inner_hi[ax])
        n, step = fitted(hi - lo, dx)
        parts = [lo + step * (np.arange(n) + 0.5)]
        tags = [np.zeros(n, dtype=np.int8)]
        if closed[ax][0]:
            parts.insert(0, lo - dx * (np.arange(layers)[::-1] + 0.5))
            tags.insert(0, np.array([5] * (layers - 1) + [-1], dtype=np.int8))
        if closed[ax][1]:
            parts.append(hi + dx * (np.arange(layers) + 0.5))
            tags.append(np.array([2] + [5] * (layers - 1), dtype=np.int8))
        axes.append(np.concatenate(parts))
        face.append(np.concatenate(tags))
        steps.append(step)
    pts = _product(axes, dim, region, WALL)
    keep = ~inside(pts.x, inner_lo, inner_hi, dim)
    nominal = tuple(float(dx) if ax < dim else 0.0 for ax in range(3))
    area = _layer_areas(pts.index[keep], axes, face, steps, dim)
    return Points(pts.x[keep], pts.index[keep], pts.size, WALL, nominal, area)


def _layer_areas(index, axes, face, steps, dim):
    """Wetted area (m^2; m in 2-D) of wall_layers' points: a point in the first layer under
    a closed face (face tag -1 or 2 along the face's axis) whose coordinates along the
    other axes lie among the face's own rows (tag 0) carries the area of its cell in the
    face, the product of the face's steps along the other axes."""
    coords = _coords(index, axes, dim)
    tags = [face[ax][coords[ax]] for ax in range(dim)]
    area = np.zeros(len(coords[0]))
    for ax in range(dim):
        on_face = (tags[ax] == -1) | (tags[ax] == 2)
        for b in range(dim):
            if b != ax:
                on_face &= tags[b] == 0
        area += on_face * float(np.prod([steps[b] for b in range(dim) if b != ax]))
    return area


def combine(*blocks):
    """(positions, global ids, kinds) of several blocks; ids are block offset + index."""
    offset = 0
    xs, ids, kinds = [], [], []
    for b in blocks:
        xs.append(b.x)
        ids.append(b.index + offset)
        kinds.append(np.full(len(b.x), b.kind, dtype=np.uint8))
        offset += b.size
    return np.concatenate(xs), np.concatenate(ids), np.concatenate(kinds)


def areas(*blocks):
    """Every point's wetted wall area (m^2, m in 2-D; Points.area, 0 where a block has
    none), in the order of combine(*blocks)."""
    return np.concatenate([np.zeros(len(b.x)) if b.area is None else b.area for b in blocks])


def volumes(dim, *blocks):
    """Every point's volume (m^3, area in 2-D), in the order of combine(*blocks): its
    block's lattice cell (wall layers count dx^dim)."""
    return np.concatenate([np.full(len(b.x), b.volume(dim)) for b in blocks])


def hydrostatic_density(depth, rho0, c0, gamma, g):
    """Density (kg/m^3) of the Tait EOS that balances p = rho0 g depth (depth in m below the
    free surface)."""
    b = rho0 * c0 * c0 / gamma
    return rho0 * (1.0 + rho0 * g * np.asarray(depth) / b) ** (1.0 / gamma)


def still_water_density(depth, rho0, c0, gamma, g):
    """Density (kg/m^3) of still water in hydrostatic equilibrium under the Tait EOS,
    dp/d(depth) = rho g exactly (depth in m below the free surface; parsph/physics/
    still_water.py, whose rho_s it is): rho0 (1 + (1 - 1/gamma) rho0 g depth / B)^(1/(gamma-1))."""
    b = rho0 * c0 * c0 / gamma
    q = 1.0 + (1.0 - 1.0 / gamma) * rho0 * g * np.asarray(depth) / b
    return rho0 * q ** (1.0 / (gamma - 1.0))
