"""Halo exchange, periodic images and migration (DESIGN.md §2).

Along the slab axis each rank sends copies of the particles in its first and last cell layer
to its two neighbours (non-blocking sends of one contiguous float64 buffer each way); along
a periodic slab axis the first and last ranks are neighbours and the copies are shifted by
the period. With one rank the rank is its own neighbour: the same messages, to itself.
Periodic axes other than the slab axis are closed by local shifted images, made after the
slab exchange so that corner cells are covered.

The halo remembers which rows it sent and where it put what it received, so that fields
computed after the first exchange (nu_t, wall pressure) are refreshed by `update` with the
same messages, and so that the per-step sort can remap the rows (`reorder`).
"""

import numpy as np
from mpi4py import MPI

from ..particles import HALO, STATE, ncols, pack, unpack, write_columns

LEFTWARD = 11  # message tags: direction of travel along the slab axis
RIGHTWARD = 12


class ParticleLost(RuntimeError):
    """A particle moved further than one slab in one step (or out of the domain)."""


class Halo:
    def __init__(self, comm, slabs, grid, lo, hi, periodic):
        self.comm = comm
        self.slabs = slabs
        self.grid = grid
        self.length = np.asarray(hi, dtype=np.float64) - np.asarray(lo, dtype=np.float64)
        self.periodic = tuple(bool(p) for p in periodic)
        self.image_axes = [ax for ax in range(grid.dim) if self.periodic[ax] and ax != slabs.axis]
        self.send_left = self.send_right = np.zeros(0, dtype=np.int64)
        self.recv_left = self.recv_right = np.zeros(0, dtype=np.int64)
        self.images = []  # per image axis: (source rows, image rows)

    # -- point-to-point with the two neighbours ---------------------------------------------

    def _swap(self, to_left, to_right, width):
        """Send buffers (m, width) to the left and right neighbours; return what arrives from
        the left and from the right."""
        mpi = self.comm.mpi
        left, right = self.slabs.left, self.slabs.right
        counts_out = [np.array([len(to_left)], dtype=np.int64), np.array([len(to_right)], dtype=np.int64)]
        counts_in = [np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64)]
        reqs = [mpi.Irecv(counts_in[0], source=left, tag=RIGHTWARD),
                mpi.Irecv(counts_in[1], source=right, tag=LEFTWARD),
                mpi.Isend(counts_out[0], dest=left, tag=LEFTWARD),
                mpi.Isend(counts_out[1], dest=right, tag=RIGHTWARD)]
        MPI.Request.Waitall(reqs)
        from_left = np.empty((int(counts_in[0][0]), width), dtype=np.float64)
        from_right = np.empty((int(counts_in[1][0]), width), dtype=np.float64)
        to_left = np.ascontiguousarray(to_left)
        to_right = np.ascontiguousarray(to_right)
        reqs = [mpi.Irecv(from_left, source=left, tag=RIGHTWARD),
                mpi.Irecv(from_right, source=right, tag=LEFTWARD),
                mpi.Isend(to_left, dest=left, tag=LEFTWARD),
                mpi.Isend(to_right, dest=right, tag=RIGHTWARD)]
        MPI.Request.Waitall(reqs)
        return from_left, from_right

    def _shift(self, buf, direction):
        """Shift the positions in a packed buffer (columns 2..4 of HALO/STATE layouts) when it
        crosses the periodic end of the slab axis."""
        ax = self.slabs.axis
        if not self.slabs.periodic or len(buf) == 0:
            return buf
        if direction == LEFTWARD and self.slabs.rank == 0:
            buf[:, 2 + ax] += self.length[ax]
        elif direction == RIGHTWARD and self.slabs.rank == self.slabs.size - 1:
            buf[:, 2 + ax] -= self.length[ax]
        return buf

    # -- migration ---------------------------------------------------------------------------

    def wrap(self, x):
        """Fold positions into the period along periodic axes (in place)."""
        for ax in range(self.grid.dim):
            if self.periodic[ax]:
                lo = self.grid.origin[ax]
                x[:, ax] = lo + np.mod(x[:, ax] - lo, self.length[ax])

    def migrate(self, ps, multihop=False):
        """Owned rows `ps` (halo rows already dropped; consumed) -> the rows this rank owns now.
        `ps` is a Particles set, or a joined.Joined one (the step loop's: the result is then one
        too, its columns not copied).

        In the step loop a particle moves at most one slab (checked). After the faces moved
        (multihop) particles travel neighbour to neighbour until every one is home: one
        Allreduce of the number still travelling per round, at most P - 1 rounds."""
        me = self.slabs.rank
        while True:
            owner = self.slabs.owner(self.grid.coord(ps.x, self.slabs.axis))
            away = owner != me
            if multihop:
                if self.comm.sum_int([int(np.count_nonzero(away))])[0] == 0:
                    return ps
                go_left = away & ((owner == self.slabs.left) |
                                  ((owner < me) & (owner != self.slabs.right)))
            else:
                go_left = owner == self.slabs.left
                stray = away & ~go_left & (owner != self.slabs.right)
                if np.any(stray):
                    i = int(np.flatnonzero(stray)[0])
                    raise ParticleLost(f"particle {int(ps.id[i])} at {ps.x[i].tolist()} moved "
                                       f"more than one slab in one step")
            if self.comm.size == 1:
                return ps
            go_right = away & ~go_left
            from_left, from_right = self._swap(pack(ps, np.flatnonzero(go_left), STATE),
                                               pack(ps, np.flatnonzero(go_right), STATE),
                                               ncols(STATE))
            kept = ps.restrict(~away) if np.any(away) else ps
            ps = kept.append([unpack(from_left, STATE, True), unpack(from_right, STATE, True)])
            if not multihop:
                return ps

    # -- halo --------------------------------------------------------------------------------

    def build(self, ps):
        """Owned rows `ps` (consumed) -> owned rows followed by halo rows (slab neighbours,
        then images), of the type of `ps` (Particles, or joined.Joined)."""
        n = len(ps)
        ax = self.slabs.axis
        col = self.grid.coord(ps.x, ax)
        self.send_left = np.flatnonzero(col == self.slabs.lo)
        self.send_right = np.flatnonzero(col == self.slabs.hi - 1)
        if self.slabs.left == MPI.PROC_NULL:
            self.send_left = self.send_left[:0]
        if self.slabs.right == MPI.PROC_NULL:
            self.send_right = self.send_right[:0]
        from_left, from_right = self._swap(
            self._shift(pack(ps, self.send_left, HALO), LEFTWARD),
            self._shift(pack(ps, self.send_right, HALO), RIGHTWARD), ncols(HALO))
        nl, nr = len(from_left), len(from_right)
        self.recv_left = np.arange(n, n + nl)
        self.recv_right = np.arange(n + nl, n + nl + nr)
        allrows = ps.append([unpack(from_left, HALO, False), unpack(from_right, HALO, False)])
        self.images = []
        for iax in self.image_axes:
            c = self.grid.coord(allrows.x, iax)
            last = self.grid.shape[iax] - 1
            low = np.flatnonzero(c == 0)
            high = np.flatnonzero(c == last)
            start = len(allrows)
            imgs = []
            for rows, sign in ((low, 1.0), (high, -1.0)):
                img = allrows.take(rows)
                img.owned[:] = False
                img.x[:, iax] += sign * self.length[iax]
                imgs.append(img)
            src = np.concatenate([low, high])
            self.images.append((src, np.arange(start, start + len(src))))
            allrows = allrows.append(imgs)
        return allrows

    def reorder(self, order):
        """Remap the remembered rows after the rows were permuted by `order`."""
        inv = np.empty_like(order)
        inv[order] = np.arange(len(order))
        for name in ("send_left", "send_right", "recv_left", "recv_right"):
            setattr(self, name, inv[getattr(self, name)])
        self.images = [(inv[src], inv[dst]) for src, dst in self.images]

    def update(self, ps, names):
        """Refresh columns `names` of the halo rows from their owners (no position shift)."""
        from_left, from_right = self._swap(pack(ps, self.send_left, names),
                                           pack(ps, self.send_right, names), ncols(names))
        write_columns(ps, self.recv_left, from_left, names)
        write_columns(ps, self.recv_right, from_right, names)
        # images in the order they were made, so that images of images see fresh values
        for src, dst in self.images:
            for name in names:
                col = getattr(ps, name)
                col[dst] = col[src]
