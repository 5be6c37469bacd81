"""Snapshots and checkpoints in HDF5 (DESIGN.md §3, §5).

Every rank writes its own rows into one file through the MPI-IO driver, at the offset given
by an exclusive scan of the row counts; no rank sees another's particles. Datasets under
/particles: id (int64), kind (uint8: 0 fluid, 1 wall), position and velocity (N x 3),
density, pressure, mass, nu_t (N). Root attributes: time, step, dt, dim, case, parameters
(JSON), version. A checkpoint adds /state (acceleration, drho_dt, shift: what the
integrator needs to continue bit for bit) and is written to a temporary name, then renamed.
"""

import json
import os
from pathlib import Path

import h5py
import numpy as np

# dataset name -> particle column
SNAPSHOT = {"id": "id", "kind": "kind", "position": "x", "velocity": "v", "density": "rho",
            "pressure": "p", "mass": "mass", "nu_t": "nu_t"}
STATE = {"acceleration": "a", "drho_dt": "drho", "shift": "shift"}


def require_mpi():
    """Raise with the fixing command when h5py was built without MPI."""
    if not h5py.get_config().mpi:
        raise RuntimeError(
            "h5py lacks MPI support; rebuild it against parallel HDF5: "
            "CC=mpicc HDF5_MPI=ON HDF5_PKGCONFIG_NAME=hdf5-openmpi CFLAGS='-g0 -O2' "
            "pip install --no-binary=h5py --no-build-isolation --force-reinstall h5py "
            "(or run scripts/bootstrap.sh)")


def _write(comm, path, ps, rows, attrs, datasets):
    n = int(np.count_nonzero(rows)) if rows.dtype == bool else len(rows)
    offset, total = comm.offset(n)
    with h5py.File(path, "w", driver="mpio", comm=comm.mpi) as f:
        for key, value in attrs.items():
            f.attrs[key] = value
        for group, mapping in datasets.items():
            g = f.create_group(group)
            for dname, col in mapping.items():
                arr = getattr(ps, col)[rows]
                dset = g.create_dataset(dname, shape=(total,) + arr.shape[1:], dtype=arr.dtype)
                if n:
                    dset[offset:offset + n] = arr
    return total


def write_snapshot(comm, path, ps, attrs, fields=None):
    """Owned rows of `ps` into snapshot `path`, collectively; returns the global row count.
    `fields`: dataset names to write (id and position always), None for all."""
    mapping = SNAPSHOT if fields is None else {
        k: v for k, v in SNAPSHOT.items() if k in ("id", "position") or k in fields}
    return _write(comm, path, ps, ps.owned, attrs, {"particles": mapping})


def write_checkpoint(comm, path, ps, attrs):
    """Like write_snapshot with the integrator state, via a temporary file and a rename, so
    that a crash during the write leaves the previous checkpoint intact."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    total = _write(comm, tmp, ps, ps.owned, dict(attrs, complete=1, particles=comm.offset(
                   int(np.count_nonzero(ps.owned)))[1]),
                   {"particles": SNAPSHOT, "state": STATE})
    comm.barrier()
    if comm.is_root:
        os.replace(tmp, path)
    comm.barrier()
    return total


class CheckpointError(RuntimeError):
    """A checkpoint that cannot be used (missing, truncated, incomplete)."""


def check_checkpoint(path):
    """Raise CheckpointError unless `path` is a complete checkpoint (serial h5py; any rank)."""
    try:
        with h5py.File(path, "r") as f:
            if int(f.attrs.get("complete", 0)) != 1 or "state" not in f:
                raise CheckpointError(f"{path} is not a complete checkpoint")
            n = int(f.attrs["particles"])
            for group, mapping in (("particles", SNAPSHOT), ("state", STATE)):
                for name in mapping:
                    if f[group][name].shape[0] != n:
                        raise CheckpointError(f"{path}: /{group}/{name} has "
                                              f"{f[group][name].shape[0]} rows, expected {n}")
                    if n:
                        f[group][name][n - 1]  # the last row must be readable
    except CheckpointError:
        raise
    except (OSError, KeyError, ValueError) as e:
        raise CheckpointError(f"checkpoint {path} is damaged or truncated: {e}") from None


def latest_checkpoint(directory):
    """The newest complete checkpoint in `directory` (by step), skipping damaged ones;
    returns (path, [(skipped path, reason)])."""
    skipped = []
    for path in sorted(Path(directory).glob("*.h5"), reverse=True):
        try:
            check_checkpoint(path)
            return path, skipped
        except CheckpointError as e:
            skipped.append((path, str(e)))
    raise CheckpointError(f"no usable checkpoint in {directory}"
                          + "".join(f"; skipped {p.name}: {why}" for p, why in skipped))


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
                cols[col] = f[group][dname][lo:hi]
    return cols, attrs


def load_attrs(path):
    """Root attributes of a snapshot or checkpoint (serial h5py)."""
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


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
