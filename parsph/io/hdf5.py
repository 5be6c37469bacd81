"""Snapshots and checkpoints in HDF5 (DESIGN.md §3, §5).

Every rank writes its own rows into one file through the MPI-IO driver, at the offset given
by an exclusive scan of the row counts; no rank sees another's particles. Datasets under
/particles: id (int64), kind (uint8: 0 fluid, 1 wall), position and velocity (N x 3),
density, pressure, mass, nu_t (N). Root attributes: time, step, dt, dim, case, parameters
(JSON), version. A snapshot holds the fluid rows first, then the wall rows (root attribute
fluid_particles: the fluid count), so that each kind is one block of rows for the XDMF
sidecar's views (parsph.io.xdmf).
A checkpoint adds /state (acceleration, drho_dt, shift: what the integrator needs to
continue bit for bit) and is written to a temporary name, then renamed.
"""

import json
import os
from pathlib import Path

import h5py
import numpy as np

from ..particles import FLUID
from .errors import OutputError, os_reason, reason

# dataset name -> particle column
SNAPSHOT = {"id": "id", "kind": "kind", "position": "x", "velocity": "v", "density": "rho",
            "pressure": "p", "mass": "mass", "nu_t": "nu_t"}
STATE = {"acceleration": "a", "drho_dt": "drho", "shift": "shift", "free_surface": "surface",
         "wall_area": "area"}
# state datasets that checkpoints of earlier versions lack, read as zeros (a run with particle
# shifting continued from one has no free-surface flags for its first evaluation)
OPTIONAL = {"free_surface"}
# state datasets without which an earlier version's checkpoint cannot be continued, and why
REQUIRED_SINCE = {"wall_area": "the walls' wetted areas of the wall function (December 2026)"}


def require_mpi():
    """Raise with the fixing command when h5py was built without MPI."""
    if not h5py.get_config().mpi:
        raise RuntimeError(
            "h5py lacks MPI support; rebuild it against parallel HDF5: "
            "CC=mpicc HDF5_MPI=ON HDF5_PKGCONFIG_NAME=hdf5-openmpi CFLAGS='-g0 -O2' "
            "pip install --no-binary=h5py --no-build-isolation --force-reinstall h5py "
            "(or run scripts/bootstrap.sh)")


def _write(comm, path, ps, rows, attrs, datasets):
    """Write the selected rows of `ps` collectively; returns the global row count. `rows`: a
    row selection (boolean mask or indices), or a list of them written one after the other,
    each as the blocks of ranks 0, 1, ... at the offsets of an exclusive scan of its counts."""
    slabs, total = [], 0
    for sel in rows if isinstance(rows, list) else [rows]:
        index = np.flatnonzero(sel) if sel.dtype == bool else np.asarray(sel)
        offset, count = comm.offset(len(index))
        slabs.append((index, total + offset))
        total += count
    # No `with`: after a failed write on this rank the others are in another collective
    # call, so closing the file (collective) would hang; the OutputError goes up to the
    # command line, which aborts the job (parsph.cli).
    try:
        f = h5py.File(path, "w", driver="mpio", comm=comm.mpi)
        for key, value in attrs.items():
            f.attrs[key] = value
        for group, mapping in datasets.items():
            g = f.create_group(group)
            for dname, col in mapping.items():
                column = getattr(ps, col)
                dset = g.create_dataset(dname, shape=(total,) + column.shape[1:],
                                        dtype=column.dtype)
                for index, start in slabs:
                    if len(index):
                        dset[start:start + len(index)] = column[index]
        f.close()
    except OSError as e:
        why = os_reason(path, total * sum(_row_bytes(ps, m) for m in datasets.values()))
        raise OutputError(f"cannot write {path}: {why or reason(e)}") from e
    return total


def _row_bytes(ps, mapping):
    """Bytes a row takes in the datasets of `mapping` (where a file of n rows ends)."""
    return sum(getattr(ps, col).itemsize * int(np.prod(getattr(ps, col).shape[1:]))
               for col in mapping.values())


def write_snapshot(comm, path, ps, attrs, fields=None):
    """Owned rows of `ps` into snapshot `path`, collectively, fluid rows first, then wall rows
    (so that each kind is one contiguous block, which the XDMF sidecar's views map);
    the root attribute `fluid_particles` holds the global fluid count. Returns the global
    counts (fluid, wall). `fields`: dataset names to write (id and position always), None for
    all."""
    mapping = SNAPSHOT if fields is None else {
        k: v for k, v in SNAPSHOT.items() if k in ("id", "position") or k in fields}
    fluid = ps.owned & (ps.kind == FLUID)
    wall = ps.owned & (ps.kind != FLUID)
    n_fluid = int(comm.sum_int([np.count_nonzero(fluid)])[0])
    total = _write(comm, path, ps, [fluid, wall], dict(attrs, fluid_particles=n_fluid),
                   {"particles": mapping})
    return n_fluid, total - n_fluid


def write_checkpoint(comm, path, ps, attrs):
    """Like write_snapshot with the integrator state, crash-safe: the rows go to a temporary
    name; once every rank has written and the file is closed, rank 0 marks it complete (the
    `complete` attribute is the last thing written), flushes it to disk (fsync) and renames
    it. A crash or a failed write at any point leaves the previous checkpoints as they were,
    and a file without the mark is never taken for a checkpoint."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    n = int(np.count_nonzero(ps.owned))
    total = _write(comm, tmp, ps, ps.owned, dict(attrs, complete=0, particles=comm.offset(n)[1]),
                   {"particles": SNAPSHOT, "state": STATE})
    comm.barrier()
    if comm.is_root:
        with _reporting(path):
            with h5py.File(tmp, "r+") as f:
                f.attrs["complete"] = 1
            fsync(tmp)
            os.replace(tmp, path)
            fsync(path.parent)
    comm.barrier()
    return total


def fsync(path):
    """Flush a file's (or a directory's: a rename) data and metadata to the disk."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def replace_file(path, write):
    """write(temporary path) for a file in path's directory; sync it, rename it to path.
    Raises OutputError when the file system refuses."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")  # opened as usual: umask applies
    try:
        write(tmp)
        fsync(tmp)
        os.replace(tmp, path)
    except BaseException as e:
        tmp.unlink(missing_ok=True)
        if isinstance(e, OSError):
            raise OutputError(f"cannot write {path}: {reason(e)}") from e
        raise


class _reporting:
    """Turn an OSError while writing `path` into an OutputError naming the file and why."""

    def __init__(self, path):
        self.path = path

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        if isinstance(exc, OSError):
            raise OutputError(f"cannot write {self.path}: {reason(exc)}") from exc
        return False


class CheckpointError(RuntimeError):
    """A checkpoint that cannot be used (missing, truncated, incomplete)."""


def check_checkpoint(path):
    """Raise CheckpointError unless `path` is a complete checkpoint (serial h5py; one rank).
    Returns its root attributes."""
    try:
        with h5py.File(path, "r") as f:
            if int(f.attrs.get("complete", 0)) != 1 or "state" not in f:
                raise CheckpointError(f"{path} is not a complete checkpoint")
            n = int(f.attrs["particles"])
            for name, what in REQUIRED_SINCE.items():
                if name not in f["state"]:
                    raise CheckpointError(f"{path} was written by a version of parsph before "
                                          f"{what}; continue it with the code that wrote it")
            for group, mapping in (("particles", SNAPSHOT), ("state", STATE)):
                for name in mapping:
                    if name in OPTIONAL and name not in f[group]:
                        continue
                    if f[group][name].shape[0] != n:
                        raise CheckpointError(f"{path}: /{group}/{name} has "
                                              f"{f[group][name].shape[0]} rows, expected {n}")
                    if n:
                        f[group][name][n - 1]  # the last row must be readable
            return _attrs(f)
    except CheckpointError:
        raise
    except (OSError, KeyError, ValueError) as e:
        if _lock_refused(e):
            raise CheckpointError(f"cannot open {path}: the file system refuses HDF5's file "
                                  f"locks ({reason(e)}); set HDF5_USE_FILE_LOCKING=FALSE") from None
        raise CheckpointError(f"checkpoint {path} is damaged or truncated: {e}") from None


def _lock_refused(exc):
    text = str(exc).lower()
    return "unable to lock file" in text or "file locking" in text


def checkpoints(directory):
    """Checkpoint files in `directory`, newest (highest step) first."""
    return sorted(Path(directory).glob("*_[0-9]*[0-9].h5"), reverse=True)


def latest_checkpoint(directory, run_id=None):
    """The newest complete checkpoint in `directory` (by step), skipping damaged ones and,
    with `run_id`, those of other runs; returns (path, [(skipped path, reason)])."""
    skipped = []
    for path in checkpoints(directory):
        try:
            attrs = check_checkpoint(path)
        except CheckpointError as e:
            skipped.append((path, str(e)))
            continue
        if run_id is not None and attrs.get("run_id", run_id) != run_id:
            skipped.append((path, f"it belongs to another run ({attrs.get('run_id')}, "
                                  f"not {run_id})"))
            continue
        return path, skipped
    raise CheckpointError(f"no usable checkpoint in {directory}"
                          + "".join(f"; skipped {p.name}: {why}" for p, why in skipped))


def rotate_checkpoints(directory, run_id, keep):
    """Remove all but the `keep` newest checkpoints of run `run_id` from `directory` (rank 0
    only, after a checkpoint was written); returns the removed paths."""
    mine = []
    for path in checkpoints(directory):
        try:
            with h5py.File(path, "r") as f:
                if f.attrs.get("run_id") == run_id and int(f.attrs.get("complete", 0)) == 1:
                    mine.append(path)
        except OSError:
            continue
    removed = mine[keep:]
    for path in removed:
        path.unlink()
    return removed


def read_checkpoint(comm, path):
    """This rank's contiguous block of rows of a checkpoint: (columns by particle column
    name, root attributes). Rows go to their owners afterwards, by migration."""
    with h5py.File(path, "r", driver="mpio", comm=comm.mpi) as f:
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        n = int(attrs["particles"])
        lo = n * comm.rank // comm.size
        hi = n * (comm.rank + 1) // comm.size
        cols = {}
        for group, mapping in (("particles", SNAPSHOT), ("state", STATE)):
            for dname, col in mapping.items():
                if dname in OPTIONAL and dname not in f[group]:
                    continue
                cols[col] = f[group][dname][lo:hi]
    return cols, attrs


class LegacySnapshot(Exception):
    """A snapshot of an earlier version, its rows not grouped by kind (no fluid_particles)."""


def snapshot_summary(path):
    """(time, (fluid rows, wall rows)) of a snapshot file (serial h5py, rank 0 at a
    restart); raises OSError when it cannot be read, LegacySnapshot for the row order of
    an earlier version (kept on disk, readable by parsph.io.load, but not by the XDMF)."""
    try:
        with h5py.File(path, "r") as f:
            total = int(f["particles/id"].shape[0])
            if "fluid_particles" not in f.attrs:
                raise LegacySnapshot(f"{path} has its rows in the order of an earlier version")
            fluid = int(f.attrs["fluid_particles"])
            return float(f.attrs["time"]), (fluid, total - fluid)
    except KeyError as e:
        raise OSError(f"{path} is not a complete snapshot: {e}") from None


def _attrs(f):
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def load_attrs(path):
    """Root attributes of a snapshot or checkpoint (serial h5py)."""
    with h5py.File(path, "r") as f:
        return _attrs(f)


def load(path):
    """Read a snapshot or checkpoint: dict of the root attributes ('parameters' decoded from
    JSON) and the datasets (numpy arrays) by name."""
    out = {}
    with h5py.File(path, "r") as f:
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        if "parameters" in attrs:
            attrs["parameters"] = json.loads(attrs["parameters"])
        out["attrs"] = attrs
        for group in f:
            for name, dset in f[group].items():
                out[name] = dset[...]
    return out
