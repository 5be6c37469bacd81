"""The bands of rows of the force pass (a thread each, forces.band_pass) and the sums that
its rows collect from both sides of their pairs (records.Sums).

A row's sums are complete once the walk has passed it, so a band keeps the sums of its
unfinished rows in rings: the furthest later neighbour of any row so far, rounded up to a
power of two (4,096 rows for the dam break's 10,850 fluid rows at dx = 0.04 m, two z-layers
of cells), instead of arrays over all rows.
"""

import numba as nb
import numpy as np

from ..particles import FLUID
from .records import Sums


@nb.njit(cache=True, parallel=True)
def row_work(cell, ranges, kind, fluid_before, work):
    """work[a]: the candidate neighbours of row a in the force pass (only the fluid ones for
    a wall row), what the bands are balanced by: each pair counts for both of its rows, as
    a pair across two bands is half computed in each."""
    for a in nb.prange(cell.shape[0]):
        c = cell[a]
        m = 0
        for k in range(9):
            j0 = ranges[c, k, 0]
            j1 = ranges[c, k, 1]
            if j1 > j0:
                m += j1 - j0 if kind[a] == FLUID else fluid_before[j1] - fluid_before[j0]
        work[a] = m


@nb.njit(cache=True)
def band_reach(cell, ranges, fluid_before, bounds, starts):
    """starts[t]: the first row that can be a neighbour of a row of band t (the band's walk
    begins there); returns how many fluid rows can hold unfinished sums at once in a walk:
    at row a, those from a to the furthest later neighbour of any row up to a (a row's sums
    are complete once the walk passes it)."""
    n = cell.shape[0]
    t = bounds.shape[0] - 2
    earliest = n
    for a in range(n - 1, -1, -1):
        # the rows of a cell are consecutive and share its ranges: read them once a cell
        for k in range(9 if a == n - 1 or cell[a] != cell[a + 1] else 0):
            if ranges[cell[a], k, 1] > ranges[cell[a], k, 0]:
                earliest = min(earliest, ranges[cell[a], k, 0])
        while t >= 0 and bounds[t] >= a:
            starts[t] = min(earliest, bounds[t])
            t -= 1
    while t >= 0:
        starts[t] = 0
        t -= 1
    furthest = 0
    window = 1
    for a in range(n):
        for k in range(9 if a == 0 or cell[a] != cell[a - 1] else 0):
            furthest = max(furthest, fluid_before[ranges[cell[a], k, 1]])
        window = max(window, furthest - fluid_before[a] + 1)
    return window


def pair_sums(model, cells, kind, fluid_before, bands=1):
    """The Sums record (records.py) of a force pass in `bands` bands of rows (about equal
    work, row_work; a thread each): the sums a fluid row collects from both sides of its
    pairs, in a ring for each band of at least band_reach's rows, and the renormalisation
    matrix of every fluid row; an option that is off has no rows."""
    n = len(kind)
    nf = int(fluid_before[-1])
    work = np.empty(n, dtype=np.int64)
    row_work(cells.cell, cells.ranges, kind, fluid_before, work)
    np.cumsum(work, out=work)
    bounds = np.searchsorted(work, np.arange(bands + 1) * (int(work[-1]) if n else 0) // bands)
    bounds[0], bounds[-1] = 0, n
    starts = np.empty(bands, dtype=np.int64)
    window = band_reach(cells.cell, cells.ranges, fluid_before, bounds, starts)
    # a power of two, so that a row's slot is its index's low bits (no division per pair)
    window = 1 << (window - 1).bit_length()
    ring = np.zeros((bands * window, 30))
    ring[:, 25] = 1e30  # the nearest wall distance so far
    return Sums(fluid_before, bounds, starts, window,
                ring[:, :15] if model.strain_in_pass else ring[:0, :15],
                ring[:, 15:22] if model.shift_a > 0.0 else ring[:0, 15:22],
                ring[:, 22:30] if model.wall_law else ring[:0, 22:30],
                np.zeros((nf if model.renorm else 0, 6)))
