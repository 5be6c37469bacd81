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
def row_extent(cell, ranges, kind, fluid_before, work, first, last):
    """For every row a of the force pass: work[a], its candidate neighbours (only the fluid
    ones for a wall row), what the bands are balanced by (each pair counts for both of its
    rows, as a pair across two bands is half computed in each); first[a], the first row
    that can be its neighbour; last[a], the fluid index after its last possible neighbour."""
    for a in nb.prange(cell.shape[0]):
        c = cell[a]
        m = 0
        lo = a
        hi = 0
        for k in range(9):
            j0 = ranges[c, k, 0]
            j1 = ranges[c, k, 1]
            if j1 > j0:
                m += j1 - j0 if kind[a] == FLUID else fluid_before[j1] - fluid_before[j0]
                lo = min(lo, j0)
                hi = max(hi, fluid_before[j1])
        work[a] = m
        first[a] = lo
        last[a] = hi


def pair_sums(model, cells, kind, fluid_before, bands=1):
    """The Sums record (records.py) of a force pass in `bands` bands of rows (about equal
    work, row_extent; a thread each): the sums a fluid row collects from both sides of its
    pairs, in a ring for each band of at least the fluid rows that can hold unfinished sums
    at once (at row a, those from a to the furthest later neighbour of any row up to a: a
    row's sums are complete once the walk passes it), and the renormalisation matrix of
    every fluid row; an option that is off has no rows."""
    n = len(kind)
    nf = int(fluid_before[-1])
    work, first, last = (np.empty(n, dtype=np.int64) for _ in range(3))
    row_extent(cells.cell, cells.ranges, kind, fluid_before, work, first, last)
    total = np.cumsum(work)
    bounds = np.searchsorted(total, np.arange(bands + 1) * (int(total[-1]) if n else 0) // bands)
    bounds[0], bounds[-1] = 0, n
    # a band's walk starts at the first row that can be a neighbour of one of its rows
    earliest = np.append(np.minimum.accumulate(first[::-1])[::-1], n)
    starts = np.minimum(earliest[bounds[:-1]], bounds[:-1])
    window = int(np.max(np.maximum.accumulate(last) - fluid_before[:-1], initial=0)) + 1
    # a power of two, so that a row's slot is its index's low bits (no division per pair)
    window = 1 << (window - 1).bit_length()
    ring = np.zeros((bands * window, 26))
    ring[:, 22] = 1e30  # the nearest wall distance so far
    return Sums(fluid_before, bounds, starts, window,
                ring[:, :15] if model.strain_in_pass else ring[:0, :15],
                ring[:, 15:19] if model.shift_a > 0.0 else ring[:0, 15:19],
                ring[:, 19:26] if model.wall_law else ring[:0, 19:26],
                np.zeros((nf if model.renorm else 0, 6)))
