"""Files: collective HDF5 snapshots and checkpoints, the XDMF sidecar, CSV tables.

`load(path)` reads a snapshot or checkpoint in a plain Python session (serial h5py)."""

from .hdf5 import load

__all__ = ["load"]
