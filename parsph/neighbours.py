"""Global cell grid and cell-linked lists.

The grid (origin, per-axis cell size >= kernel support 2h) is global: a particle's cell
follows from its position alone, the same on every rank. Along a periodic axis the cell size
is stretched so that the period holds a whole number of cells; elsewhere it equals the
support. In 2-D the z axis has a single cell.

Each step the rows a rank holds are sorted by (cell, global id). The cells of a grid row
along x are then contiguous in memory, so the neighbourhood of a cell is 3 (2-D) or 9 (3-D)
contiguous row ranges, visited in a fixed order: every particle sees the same neighbours in
the same order whatever the number of ranks (DESIGN.md §2, determinism).
"""

import math
from dataclasses import dataclass

import numba as nb
import numpy as np

from .config import ConfigError


@dataclass(frozen=True)
class Grid:
    """The global cell grid: origin (m), cell size per axis (m), cells per axis."""

    origin: np.ndarray
    size: np.ndarray
    shape: np.ndarray
    dim: int

    @classmethod
    def for_domain(cls, lo, hi, periodic, support, dim):
        lo = np.asarray(lo, dtype=np.float64)
        hi = np.asarray(hi, dtype=np.float64)
        size = np.full(3, float(support))
        shape = np.ones(3, dtype=np.int64)
        for ax in range(dim):
            length = hi[ax] - lo[ax]
            if periodic[ax]:
                n = int(np.floor(length / support * (1.0 + 1e-12)))
                if n < 3:
                    raise ConfigError(
                        f"periodic axis {'xyz'[ax]} is {length:g} m long; it must hold at "
                        f"least 3 kernel supports ({3 * support:g} m)")
                size[ax] = length / n
                shape[ax] = n
            else:
                shape[ax] = max(1, int(np.ceil(length / support)))
        if dim == 2:
            size[2] = 1.0
        return cls(lo, size, shape, dim)

    def coords(self, x):
        """Integer global cell coordinates (n, 3) of positions x (n, 3)."""
        c = np.empty((x.shape[0], 3), dtype=np.int64)
        _cell_coords(x, self.origin, self.size, self.dim, c)
        return c

    def coord(self, x, axis):
        """Integer global cell coordinate along `axis` of positions x (n, 3): column `axis`
        of coords(x), without the other two."""
        c = np.empty(x.shape[0], dtype=np.int64)
        _cell_coord(x, self.origin, self.size, self.dim, axis, c)
        return c


@nb.njit(cache=True)
def _cell_coords(x, origin, size, dim, out):
    """out[i, k] = floor((x[i, k] - origin[k]) / size[k]), 0 along z in 2-D (one loop instead
    of numpy's three temporaries: 0.8 against 5.4 ms for 180,000 rows, the same values)."""
    for i in range(x.shape[0]):
        for k in range(3):
            out[i, k] = int(math.floor((x[i, k] - origin[k]) / size[k])) if k < dim else 0


@nb.njit(cache=True)
def _cell_coord(x, origin, size, dim, axis, out):
    """Column `axis` of _cell_coords."""
    for i in range(x.shape[0]):
        out[i] = int(math.floor((x[i, axis] - origin[axis]) / size[axis])) if axis < dim else 0


@dataclass
class CellList:
    """Cells of the rows a rank holds, after sorting by (cell, id).

    lo: global coordinates of the first local cell; dims: local cells per axis;
    cell: local linear cell index of every row; start: first row of every local cell
    (CSR, one more entry than cells); ranges: for every local cell, the (start, end) row
    ranges of its 9 neighbour rows (empty where a row lies outside the local grid)."""

    lo: np.ndarray
    dims: np.ndarray
    cell: np.ndarray
    start: np.ndarray
    ranges: np.ndarray

    def global_coord(self, rows, axis):
        """Global cell coordinate along `axis` of the rows selected by `rows` (the cell the
        sort put them in; the linear index is x fastest, as in sort_order)."""
        cell = self.cell[rows]
        if axis == 0:
            local = cell % self.dims[0]
        elif axis == 1:
            local = (cell // self.dims[0]) % self.dims[1]
        else:
            local = cell // (self.dims[0] * self.dims[1])
        return local + self.lo[axis]


def sort_order(grid, x, ids):
    """Row order by (cell, id), and the local cell bookkeeping before reordering.

    Returns (order, lo, dims, linear cell index of every row in the original order)."""
    c = grid.coords(x)
    if len(c) == 0:
        lo = np.zeros(3, dtype=np.int64)
        dims = np.ones(3, dtype=np.int64)
        return np.zeros(0, dtype=np.int64), lo, dims, np.zeros(0, dtype=np.int64)
    # per column: numpy's axis-0 reduction over an (n, 3) array is ~15 times slower
    lo = np.array([c[:, k].min() for k in range(3)], dtype=np.int64)
    dims = np.array([c[:, k].max() for k in range(3)], dtype=np.int64) - lo + 1
    lin = (c[:, 0] - lo[0]) + dims[0] * ((c[:, 1] - lo[1]) + dims[1] * (c[:, 2] - lo[2]))
    span = int(ids.max()) + 1
    if int(np.prod(dims)) * span < 2 ** 62:
        # one int64 key (unique, as ids are): the same order as lexsort((ids, lin)); the
        # rows arrive nearly sorted from the last step, where a stable sort is fastest
        order = np.argsort(lin * span + ids, kind="stable")
    else:
        order = np.lexsort((ids, lin))
    return order, lo, dims, lin


def build(grid, x, ids):
    """Sort order and cell list of rows with positions x and global ids; see CellList."""
    order, lo, dims, lin = sort_order(grid, x, ids)
    lin_sorted = lin[order]
    ncell = int(np.prod(dims))
    start = np.searchsorted(lin_sorted, np.arange(ncell + 1)).astype(np.int64)
    ranges = np.empty((ncell, 9, 2), dtype=np.int64)
    _neighbour_ranges(start, dims, ranges)
    return order, CellList(lo, dims, lin_sorted, start, ranges)


@nb.njit(cache=True, inline="always")
def point_cell(px, py, pz, lo, origin, size, dim):
    """Cell coordinates (cx, cy, cz) of the point (px, py, pz) in a rank's cell box whose
    first cell is lo (global), by the rule of Grid.coords (one cell along z in 2-D)."""
    cx = int(math.floor((px - origin[0]) / size[0])) - lo[0]
    cy = int(math.floor((py - origin[1]) / size[1])) - lo[1]
    cz = -lo[2]
    if dim == 3:
        cz = int(math.floor((pz - origin[2]) / size[2])) - lo[2]
    return cx, cy, cz


@nb.njit(cache=True, inline="always")
def separation(x, a, b):
    """(r_ab components, |r_ab|^2) of rows a and b of positions x (n, 3)."""
    rx = x[a, 0] - x[b, 0]
    ry = x[a, 1] - x[b, 1]
    rz = x[a, 2] - x[b, 2]
    return rx, ry, rz, rx * rx + ry * ry + rz * rz


@nb.njit(cache=True)
def _neighbour_ranges(start, dims, ranges):
    nx, ny, nz = dims[0], dims[1], dims[2]
    for cz in range(nz):
        for cy in range(ny):
            for cx in range(nx):
                c = cx + nx * (cy + ny * cz)
                x0 = max(cx - 1, 0)
                x1 = min(cx + 1, nx - 1)
                k = 0
                for dz in range(-1, 2):
                    for dy in range(-1, 2):
                        y = cy + dy
                        z = cz + dz
                        if 0 <= y < ny and 0 <= z < nz:
                            row = nx * (y + ny * z)
                            ranges[c, k, 0] = start[row + x0]
                            ranges[c, k, 1] = start[row + x1 + 1]
                        else:
                            ranges[c, k, 0] = 0
                            ranges[c, k, 1] = 0
                        k += 1


@nb.njit(cache=True, parallel=True)
def count_pairs(x, owned, cell, ranges, radius):
    """Number of (a, b) pairs, a owned, b != a, with |r_ab| < radius; per owned row."""
    n = x.shape[0]
    out = np.zeros(n, dtype=np.int64)
    r2max = radius * radius
    for a in nb.prange(n):
        if not owned[a]:
            continue
        c = cell[a]
        m = 0
        for k in range(9):
            for b in range(ranges[c, k, 0], ranges[c, k, 1]):
                r2 = separation(x, a, b)[3]
                if r2 < r2max and b != a:
                    m += 1
        out[a] = m
    return out


@nb.njit(cache=True, parallel=True)
def fill_pairs(x, owned, cell, ranges, radius, offsets, ids, out):
    """Global ids of the neighbours of every owned row, in visiting order, into out[offsets]."""
    n = x.shape[0]
    r2max = radius * radius
    for a in nb.prange(n):
        if not owned[a]:
            continue
        c = cell[a]
        m = offsets[a]
        for k in range(9):
            for b in range(ranges[c, k, 0], ranges[c, k, 1]):
                r2 = separation(x, a, b)[3]
                if r2 < r2max and b != a:
                    out[m] = ids[b]
                    m += 1


def neighbour_ids(x, owned, ids, cells, radius):
    """Dict: global id of every owned row -> tuple of its neighbours' global ids, in order.

    For tests and diagnostics (allocates); the passes walk the cells themselves."""
    counts = count_pairs(x, owned, cells.cell, cells.ranges, radius)
    offsets = np.zeros(len(x) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    out = np.empty(offsets[-1], dtype=np.int64)
    fill_pairs(x, owned, cells.cell, cells.ranges, radius, offsets, ids, out)
    return {int(ids[a]): tuple(out[offsets[a]:offsets[a + 1]].tolist())
            for a in np.flatnonzero(owned)}
