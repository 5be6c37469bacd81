"""Slab decomposition along one axis of the global cell grid (DESIGN.md §2).

Rank r owns the cells whose coordinate along the slab axis lies in [faces[r], faces[r+1]).
Faces sit at quantiles of a cost histogram over the cell columns (one Allreduce of a short
array), each slab at least one cell wide.
"""

from dataclasses import dataclass

import numpy as np

from ..config import ConfigError
from .comm import PROC_NULL


class TooManyRanks(ConfigError):
    """The slab axis has fewer cells than there are ranks."""


@dataclass
class Slabs:
    axis: int
    faces: np.ndarray
    periodic: bool
    rank: int
    size: int

    @property
    def lo(self):
        return int(self.faces[self.rank])

    @property
    def hi(self):
        return int(self.faces[self.rank + 1])

    @property
    def left(self):
        """Rank of the lower neighbour along the axis (PROC_NULL at a closed end)."""
        if self.rank > 0:
            return self.rank - 1
        return self.size - 1 if self.periodic else PROC_NULL

    @property
    def right(self):
        if self.rank < self.size - 1:
            return self.rank + 1
        return 0 if self.periodic else PROC_NULL

    def column_sums(self, comm, columns, values, groups=None, ngroups=1):
        """Sums of `values` (rows, k) over rows, per group (`groups`: 0 .. ngroups - 1 per
        row), the same bits on any number of ranks (Comm.ordered_sum): `columns` are the
        rows' global cell columns along the slab axis, all this rank's (owned rows, in
        their sorted order). Returns (ngroups, k)."""
        values = np.asarray(values, dtype=np.float64)
        if values.ndim == 1:  # one value per row (also on a rank without rows)
            values = values[:, None]
        n = self.hi - self.lo
        key = np.asarray(columns, dtype=np.int64) - self.lo
        if groups is not None:
            key = key * ngroups + groups
        partial = np.empty((n * ngroups, values.shape[1]))
        for j in range(values.shape[1]):
            partial[:, j] = np.bincount(key, weights=values[:, j], minlength=n * ngroups)
        total = comm.ordered_sum(partial.reshape(n, -1), self.lo, int(self.faces[-1]))
        return total.reshape(ngroups, values.shape[1])

    def owner(self, column):
        """Owning rank of global cell coordinates `column` along the axis."""
        r = np.searchsorted(self.faces, column, side="right") - 1
        return np.clip(r, 0, self.size - 1)


def check_fits(ncolumns, size, axis, cell):
    """Refuse to start when a slab would be narrower than one cell."""
    if size > ncolumns:
        raise TooManyRanks(
            f"{size} ranks need at least {size} cells along the slab axis {'xyz'[axis]}, "
            f"but the domain holds {ncolumns} cells of {cell:g} m (one kernel support): "
            f"run on at most {ncolumns} ranks")


def balanced_faces(cost, size):
    """Faces (size+1 column indices) at the quantiles of the per-column cost, every slab at
    least one column wide."""
    ncol = len(cost)
    cum = np.concatenate([[0.0], np.cumsum(np.asarray(cost, dtype=np.float64))])
    total = cum[-1]
    faces = np.zeros(size + 1, dtype=np.int64)
    faces[size] = ncol
    for k in range(1, size):
        target = total * k / size
        # the column boundary whose cumulative cost is nearest the target
        j = int(np.searchsorted(cum, target))
        if j > 0 and abs(cum[j - 1] - target) <= abs(cum[min(j, ncol)] - target):
            j -= 1
        faces[k] = j
    for k in range(1, size):
        faces[k] = min(max(faces[k], faces[k - 1] + 1), ncol - (size - k))
    return faces


def predicted_imbalance(cost, faces):
    """max/mean of the slab loads that faces would give for the per-column cost."""
    cum = np.concatenate([[0.0], np.cumsum(cost)])
    loads = cum[faces[1:]] - cum[faces[:-1]]
    mean = loads.mean()
    return float(loads.max() / mean) if mean > 0 else 1.0


def column_histogram(comm, columns, ncol, weights=None):
    """Global per-column cost: local bincount, then one Allreduce."""
    local = np.bincount(np.clip(columns, 0, ncol - 1), weights=weights, minlength=ncol)
    return comm.sum(local.astype(np.float64))


def imbalance(comm, load):
    """max/mean over ranks of a per-rank load (e.g. the owned particle count)."""
    mx = comm.max([float(load)])[0]
    mean = comm.sum([float(load)])[0] / comm.size
    return mx / mean if mean > 0 else 1.0
