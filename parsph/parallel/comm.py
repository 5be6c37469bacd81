"""The communicator: the one object in parsph that owns MPI.COMM_WORLD (or a given comm).

Serial runs are one-rank runs through the same object."""

import numpy as np
from mpi4py import MPI

PROC_NULL = MPI.PROC_NULL


class Comm:
    """Thin wrapper: reductions on small numpy arrays, scans, and raw access for halos."""

    def __init__(self, mpi_comm=None):
        self.mpi = MPI.COMM_WORLD if mpi_comm is None else mpi_comm
        self.rank = self.mpi.Get_rank()
        self.size = self.mpi.Get_size()

    @property
    def is_root(self):
        return self.rank == 0

    def _reduce(self, values, op):
        arr = np.ascontiguousarray(values, dtype=np.float64)
        out = np.empty_like(arr)
        self.mpi.Allreduce(arr, out, op=op)
        return out

    def max(self, values):
        """Element-wise global maximum of a small float array."""
        return self._reduce(values, MPI.MAX)

    def min(self, values):
        return self._reduce(values, MPI.MIN)

    def sum(self, values):
        """Element-wise global sum (float64; exact for integer counts below 2^53)."""
        return self._reduce(values, MPI.SUM)

    def ordered_sum(self, partial, first, ncol):
        """The sum over all ncol cell columns of the slab axis of per-column partial sums,
        the same bits on any number of ranks. `partial` (n, ...) holds this rank's columns
        first .. first + n - 1. A column belongs to one rank, whose rows are in the same
        (cell, id) order on any decomposition, so its partial sum has the same bits on any
        rank count; the other ranks add exact zeros to it in the Allreduce, and every rank
        then adds the columns in index order."""
        part = np.ascontiguousarray(partial, dtype=np.float64)
        full = np.zeros((ncol,) + part.shape[1:])
        full[first:first + len(part)] = part
        total = np.empty_like(full)
        self.mpi.Allreduce(full, total, op=MPI.SUM)
        out = np.zeros(part.shape[1:])
        for column in total:
            out += column
        return out

    def sum_int(self, values):
        arr = np.ascontiguousarray(values, dtype=np.int64)
        out = np.empty_like(arr)
        self.mpi.Allreduce(arr, out, op=MPI.SUM)
        return out

    def gather_rows(self, values):
        """(size, k) array of every rank's k floats, on every rank (start-up and end-of-run
        reports only)."""
        arr = np.ascontiguousarray(values, dtype=np.float64)
        out = np.empty((self.size, len(arr)), dtype=np.float64)
        self.mpi.Allgather(arr, out)
        return out

    def offset(self, count):
        """(exclusive prefix sum of count over ranks, global total)."""
        mine = np.array([count], dtype=np.int64)
        before = np.zeros(1, dtype=np.int64)
        self.mpi.Exscan(mine, before, op=MPI.SUM)
        if self.rank == 0:
            before[0] = 0
        total = self.sum_int(mine)[0]
        return int(before[0]), int(total)

    def bcast(self, obj):
        """Broadcast a small Python object from rank 0 (set-up only, never in the step loop)."""
        return self.mpi.bcast(obj, root=0)

    def barrier(self):
        self.mpi.Barrier()

    def abort(self, code):
        """Kill every rank of the job with exit status `code`."""
        self.mpi.Abort(code)
