"""The statistics files of a run (parsph.statistics), written by rank 0 with serial h5py:

    DIR/statistics.h5    datasets z, volume, u, v, w, uu, vv, ww, uw, nu_t, p and, unless
                         the window began on an older checkpoint, uu_local, vv_local,
                         ww_local, uw_local (parsph.statistics; a value per bin; SI
                         units); root attributes samples, window (s), wall_stress
                         (m^2/s^2), u_tau (m/s), time (s), and the run's parameters (JSON)
    DIR/statistics.csv   the same profiles as a table (header with units)

Both are replaced atomically (hdf5.replace_file: temporary name, sync, rename), so a
killed run leaves the last complete pair.
"""

import csv
from pathlib import Path

import h5py
import numpy as np

from .hdf5 import replace_file

UNITS = {"z": "m", "volume": "m^3", "u": "m/s", "v": "m/s", "w": "m/s", "uu": "m^2/s^2",
         "vv": "m^2/s^2", "ww": "m^2/s^2", "uw": "m^2/s^2", "nu_t": "m^2/s", "p": "Pa",
         "uu_local": "m^2/s^2", "vv_local": "m^2/s^2", "ww_local": "m^2/s^2",
         "uw_local": "m^2/s^2"}


def write(out_dir, profiles, scalars, attrs):
    out_dir = Path(out_dir)
    names = list(profiles)

    def h5(tmp):
        with h5py.File(tmp, "w") as f:
            for name, values in profiles.items():
                f[name] = np.asarray(values, dtype=np.float64)
                f[name].attrs["unit"] = UNITS[name]
            for name, value in dict(attrs, **scalars).items():
                f.attrs[name] = value

    def table(tmp):
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow([f"{n} [{UNITS[n]}]" for n in names])
            for row in zip(*(profiles[n] for n in names)):
                w.writerow([f"{v:.10g}" for v in row])

    replace_file(out_dir / "statistics.h5", h5)
    replace_file(out_dir / "statistics.csv", table)
    return out_dir / "statistics.h5", out_dir / "statistics.csv"


def read(path):
    """({name: array}, {attribute: value}) of a statistics.h5."""
    with h5py.File(path, "r") as f:
        data = {k: f[k][:] for k in f}
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    return data, attrs
