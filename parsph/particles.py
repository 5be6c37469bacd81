"""Struct-of-arrays particle set.

Rows are the particles a rank holds: the ones it owns and copies of its neighbours' (halo
rows, including periodic images). After the per-step sort the two kinds are interleaved in
cell order; the boolean column `owned` tells them apart.

Columns (SI units): id (global id), kind (FLUID or WALL), x (m), v (m/s), rho (kg/m^3),
mass (kg), a (m/s^2, acceleration of the last force evaluation), drho (kg/m^3/s), shift
(m/s, particle-shifting velocity of the last evaluation, applied at the next drift), surface
(1 where the last evaluation found the fluid particle at a free surface, for the shifting),
p (Pa), nu_t (m^2/s, eddy viscosity), vw (m/s, extrapolated wall velocity of the generalised
wall boundary), area (m^2, m in 2-D: the wetted wall area a wall particle stands for,
parsph.geometry), share (1/m: rho0 area / sum_f m_f W_wf, how the wall function shares a
wall particle's area out over its fluid neighbours, from the wall pass).
"""

import numpy as np

FLUID = 0
WALL = 1
KIND_NAMES = {FLUID: "fluid", WALL: "wall"}


def fluid_prefix(kind):
    """out[r] = number of fluid rows before row r (len(kind) + 1 entries): the fluid rows in
    a row range [i, j) are out[j] - out[i], so a wall's cell ranges tell whether it is wet,
    and a fluid row's out[r] is its index among the fluid rows."""
    out = np.zeros(len(kind) + 1, dtype=np.int64)
    np.cumsum(kind == FLUID, out=out[1:])
    return out


def rows_index(index):
    """Row indices of a selection given as indices or as a boolean mask."""
    index = np.asarray(index)
    return np.flatnonzero(index) if index.dtype == np.bool_ else index.astype(np.int64, copy=False)


def gather(column, index):
    """column[index] for an array of row indices: np.take along the rows, which copies an
    (n, 3) column four times as fast as fancy indexing does (1.5 against 0.35 ms for 180,000
    rows here) and gives the same values."""
    return np.take(column, index, axis=0)


# name -> (dtype, width); width 3 columns are (n, 3) arrays.
COLUMNS = {
    "id": (np.int64, 1),
    "kind": (np.uint8, 1),
    "x": (np.float64, 3),
    "v": (np.float64, 3),
    "rho": (np.float64, 1),
    "mass": (np.float64, 1),
    "a": (np.float64, 3),
    "drho": (np.float64, 1),
    "shift": (np.float64, 3),
    "surface": (np.uint8, 1),
    "p": (np.float64, 1),
    "nu_t": (np.float64, 1),
    "vw": (np.float64, 3),
    "area": (np.float64, 1),
    "share": (np.float64, 1),
}
# What a particle carries when it changes owner, and what a checkpoint stores (nu_t: the
# eddy viscosity of the next force pass when it lags a step, Physics.strain_rate).
STATE = ("id", "kind", "x", "v", "rho", "mass", "a", "drho", "shift", "surface", "nu_t", "area")
# What a neighbour needs before the first pass of a force evaluation.
HALO = ("id", "kind", "x", "v", "rho", "mass", "nu_t")
# What a neighbour needs after the strain-rate and wall pass, before the force pass (surface
# only with particle shifting).
HALO_LATE = ("nu_t", "p", "rho", "vw", "share", "surface")


class Particles:
    """The rows a rank holds; see the module docstring for the columns."""

    def __init__(self, n=0, **columns):
        for name, (dtype, width) in COLUMNS.items():
            shape = (n, 3) if width == 3 else (n,)
            if name in columns:
                arr = np.ascontiguousarray(columns[name], dtype=dtype)
                if arr.shape != shape:
                    raise ValueError(f"column {name!r} has shape {arr.shape}, expected {shape}")
            else:
                arr = np.zeros(shape, dtype=dtype)
            setattr(self, name, arr)
        unknown = set(columns) - set(COLUMNS) - {"owned"}
        if unknown:
            raise ValueError(f"unknown particle columns: {sorted(unknown)}")
        self.owned = np.ones(n, dtype=np.bool_) if "owned" not in columns else np.asarray(
            columns["owned"], dtype=np.bool_)

    def __len__(self):
        return self.id.shape[0]

    @property
    def n_owned(self):
        return int(np.count_nonzero(self.owned))

    def take(self, index, names=tuple(COLUMNS)):
        """A new set with rows `index` (array of indices or boolean mask) of columns `names`."""
        index = rows_index(index)
        cols = {name: gather(getattr(self, name), index) for name in names}
        return Particles(len(index), owned=self.owned[index], **cols)

    def extract(self, index, names=tuple(COLUMNS)):
        """As take, but this set is consumed (left empty): the other columns are released
        first and every column taken is released as soon as it is copied, so that the
        copy never holds more than one column beside the original rows."""
        index = rows_index(index)
        owned = self.owned[index]
        self._release(set(COLUMNS) - set(names))
        cols = {}
        for name in names:
            cols[name] = gather(getattr(self, name), index)
            self._release((name,))
        self.owned = self.owned[:0]
        return Particles(len(owned), owned=owned, **cols)

    def restrict(self, mask):
        """The rows where `mask` holds (this set is consumed, as by extract)."""
        return self.extract(mask)

    def append(self, parts):
        """These rows followed by the rows of `parts` (all consumed; see concatenate)."""
        return Particles.concatenate([self] + list(parts))

    def _release(self, names):
        """Replace columns `names` by empty ones (`owned` is emptied by the caller once the
        last column is gone, as it may be the index of the rows being moved out)."""
        for name in names:
            dtype, width = COLUMNS[name]
            setattr(self, name, np.zeros((0, 3) if width == 3 else (0,), dtype=dtype))

    def values(self, name, index):
        """Column `name` of the rows `index` (a copy; see gather)."""
        return gather(getattr(self, name), index)

    def permute(self, order):
        """Reorder every column in place by the index array `order`, one column at a time."""
        for name in COLUMNS:
            setattr(self, name, gather(getattr(self, name), order))
        self.owned = self.owned[order]

    @staticmethod
    def concatenate(parts):
        """One set holding the rows of `parts` in order (the first part itself, uncopied,
        when the others are empty). The parts are consumed: each column of theirs is
        released once it is joined, so that the join holds one column beside them."""
        if all(len(p) == 0 for p in parts[1:]):
            return parts[0]
        owned = np.concatenate([p.owned for p in parts])
        cols = {}
        for name in COLUMNS:
            cols[name] = np.concatenate([getattr(p, name) for p in parts])
            for p in parts:
                p._release((name,))
        for p in parts:
            p.owned = p.owned[:0]
        return Particles(len(owned), owned=owned, **cols)


def pack(ps, index, names):
    """Rows `index` of columns `names` of `ps` (a Particles or joined.Joined set) as one
    contiguous float64 buffer (m, ncol).

    Integer columns travel bit for bit (int64 viewed as float64; uint8 cast exactly)."""
    index = np.asarray(index)
    m = index.shape[0]
    widths = [COLUMNS[n][1] for n in names]
    buf = np.empty((m, sum(widths)), dtype=np.float64)
    col = 0
    for name, width in zip(names, widths):
        src = ps.values(name, index)
        if src.dtype == np.int64:
            src = src.view(np.float64)
        buf[:, col:col + width] = src.reshape(m, width)
        col += width
    return buf


def unpack(buf, names, owned):
    """A Particles set from a buffer made by `pack`; other columns are zero."""
    m = buf.shape[0]
    cols = {}
    col = 0
    for name in names:
        dtype, width = COLUMNS[name]
        part = buf[:, col:col + width]
        if dtype == np.int64:
            arr = np.ascontiguousarray(part).view(np.int64)
        else:
            arr = part.astype(dtype)
        cols[name] = arr.reshape(m, 3) if width == 3 else arr.reshape(m)
        col += width
    return Particles(m, owned=np.full(m, owned, dtype=np.bool_), **cols)


def ncols(names):
    """Number of float64 columns that `pack` makes for `names`."""
    return sum(COLUMNS[n][1] for n in names)


def write_columns(ps, rows, buf, names):
    """Write a buffer made by `pack` into rows `rows` of the existing set `ps`."""
    col = 0
    for name in names:
        dtype, width = COLUMNS[name]
        part = buf[:, col:col + width]
        dst = getattr(ps, name)
        if dtype == np.int64:
            dst[rows] = np.ascontiguousarray(part).view(np.int64).reshape(-1)
        elif width == 3:
            dst[rows] = part
        else:
            dst[rows] = part[:, 0].astype(dtype)
        col += width
