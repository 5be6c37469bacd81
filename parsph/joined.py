"""The rows of a rank joined once a step, straight into cell order.

Between two force evaluations the rows a rank will hold come from four places: the owned rows
of the last evaluation that stay (rows `keep` of the old set, where they are), the particles
that migrated in, the neighbours' halo copies and the periodic images. Joined after each stage
by Particles.concatenate and then sorted, every column was copied two (one rank) to five
times a step. A Joined set holds them as the old set's rows `keep` followed by one set of the
rest (`extra`), in the layout the concatenations gave, and copies each column once, into
cell order (`sorted`): the same rows in the same order with the same values, so the same bits.

The old set's columns outside `carried` are not carried over: they read as zero, as after
Particles.extract(keep, carried). Whole columns (`ps.kind`, `ps.id`) are for reading; the
positions are made once and handed from stage to stage (`x`).
"""

import numba as nb
import numpy as np

from .particles import COLUMNS, Particles, gather, rows_index


class Joined:
    """Rows `keep` (increasing indices; None: all) of `base`, then the rows of `extra`.

    The base set is consumed: its columns outside `carried` are released at once, the others
    by `sorted`, one at a time as each is copied out."""

    def __init__(self, base, keep=None, carried=tuple(COLUMNS), extra=None):
        self.base = base
        if keep is not None:
            keep = rows_index(keep)
            if len(keep) == len(base):
                keep = None  # increasing and as many as the rows: every row, in order
        self.keep = keep
        self.carried = frozenset(carried)
        base._release(set(COLUMNS) - self.carried)
        self.extra = extra if extra is not None else Particles(0)
        self._x = None

    @classmethod
    def of(cls, ps):
        """`ps` as a Joined set (itself if it is one; a Particles set whole, uncopied)."""
        return ps if isinstance(ps, Joined) else cls(ps)

    @property
    def n_base(self):
        return len(self.base) if self.keep is None else len(self.keep)

    def __len__(self):
        return self.n_base + len(self.extra)

    def _whole(self, name):
        """Column `name` (or "owned") of every row, for reading: the base's rows keep (zero
        when not carried), then extra's; the base's own array when that is all."""
        if name == "owned" or name in self.carried:
            col = getattr(self.base, name)
            part = col if self.keep is None else gather(col, self.keep)
        else:
            part = np.zeros(_shape(name, self.n_base), dtype=_layout(name)[0])
        return part if len(self.extra) == 0 else np.concatenate([part, getattr(self.extra, name)])

    @property
    def x(self):
        """Positions (n, 3), made once and kept until the next stage takes them over."""
        if self._x is None:
            self._x = self._whole("x")
        return self._x

    def __getattr__(self, name):
        # a whole column other than x, read like a Particles set's
        if name in COLUMNS or name == "owned":
            return self._whole(name)
        raise AttributeError(name)

    def values(self, name, index):
        """Column `name` (or "owned") of the rows `index` (a copy)."""
        index = rows_index(index)
        nb_ = self.n_base
        out = np.zeros(_shape(name, len(index)), dtype=_layout(name)[0])
        in_base = index < nb_
        if name == "owned" or name in self.carried:
            rows = index[in_base]
            if self.keep is not None:
                rows = self.keep[rows]
            out[in_base] = gather(getattr(self.base, name), rows)
        if len(self.extra):
            out[~in_base] = gather(getattr(self.extra, name), index[~in_base] - nb_)
        return out

    def take(self, index, names=tuple(COLUMNS)):
        """A new Particles set with rows `index` of columns `names`."""
        index = rows_index(index)
        return Particles(len(index), owned=self.values("owned", index),
                         **{name: self.values(name, index) for name in names})

    def restrict(self, mask):
        """The rows where `mask` holds (no column copied but the positions, which this set
        hands over: it is not read again)."""
        mask = np.asarray(mask, dtype=np.bool_)
        nb_ = self.n_base
        keep = np.flatnonzero(mask[:nb_]) if self.keep is None else self.keep[mask[:nb_]]
        extra = self.extra.take(mask[nb_:]) if len(self.extra) else None
        out = Joined(self.base, keep, self.carried, extra)
        if self._x is not None:
            out._x, self._x = self._x[mask], None
        return out

    def append(self, parts):
        """These rows followed by the rows of the Particles sets `parts` (consumed; this set
        hands its positions over, as in restrict)."""
        parts = [p for p in parts if len(p)]
        if not parts:
            return self
        x = None if self._x is None else np.concatenate([self._x] + [p.x for p in parts])
        out = Joined(self.base, self.keep, self.carried,
                     Particles.concatenate([self.extra] + parts))
        out._x, self._x = x, None
        return out

    def materialise(self):
        """The rows as one Particles set (the base itself when it is all of them)."""
        if self.keep is None and len(self.extra) == 0 and self.carried == set(COLUMNS):
            return self.base
        return self.sorted(np.arange(len(self)))

    def sorted(self, order):
        """A Particles set of the rows in `order` (a permutation of range(len(self))), each
        column copied once; this set and its base are consumed."""
        order = np.ascontiguousarray(order, dtype=np.int64)
        n, nb_ = len(order), self.n_base
        keep = np.zeros(0, dtype=np.int64) if self.keep is None else self.keep
        every = self.keep is None
        cols = {}
        for name in ("owned",) + tuple(COLUMNS):
            dtype, width = _layout(name)
            carried = name == "owned" or name in self.carried
            out = (np.empty if carried else np.zeros)(_shape(name, n), dtype=dtype)
            gather_rows = _gather_joined3 if width == 3 else _gather_joined
            gather_rows(out, order, nb_, keep, every, getattr(self.base, name),
                        getattr(self.extra, name), carried)
            cols[name] = out
            if name != "owned":
                self.base._release((name,))
                self.extra._release((name,))
        self.base.owned = self.base.owned[:0]
        self.extra.owned = self.extra.owned[:0]
        self._x = None
        return Particles(n, **cols)


def _layout(name):
    """(dtype, width) of a column, or of "owned"."""
    return (np.bool_, 1) if name == "owned" else COLUMNS[name]


def _shape(name, n):
    return (n, 3) if _layout(name)[1] == 3 else (n,)


@nb.njit(cache=True)
def _gather_joined(out, order, n_base, keep, every, base, extra, from_base):
    """out[i] = row order[i] of (the base's rows keep, or all of them when `every`; then
    extra's rows); the base's rows are left as they are (zero) when not from_base. One
    column of one value a row (as fast as np.take)."""
    for i in range(order.shape[0]):
        j = order[i]
        if j < n_base:
            if from_base:
                out[i] = base[j if every else keep[j]]
        else:
            out[i] = extra[j - n_base]


@nb.njit(cache=True)
def _gather_joined3(out, order, n_base, keep, every, base, extra, from_base):
    """_gather_joined for (n, 3) columns (the three values written out: 1.5 times as fast
    as np.take along axis 0)."""
    for i in range(order.shape[0]):
        j = order[i]
        if j < n_base:
            if from_base:
                r = j if every else keep[j]
                out[i, 0] = base[r, 0]
                out[i, 1] = base[r, 1]
                out[i, 2] = base[r, 2]
        else:
            r = j - n_base
            out[i, 0] = extra[r, 0]
            out[i, 1] = extra[r, 1]
            out[i, 2] = extra[r, 2]
