"""parsph: weakly compressible SPH with Large Eddy Simulation, parallel over MPI.

Importing the package points Numba's kernel cache at a directory named after a hash of
the package's sources (below NUMBA_CACHE_DIR when it is set, else below
~/.cache/parsph/numba), before Numba is imported. Numba keys a cached kernel on its own
file's time stamp only, not on the functions it inlines from other modules: after a change
to the Bonet-Lok inverse (physics/correction.py) the cached eddy-viscosity pass
(physics/turbulence.py) went on running the old code. With the hash, any change to the
sources compiles anew. Numba picks a kernel's cache directory when the kernel is decorated,
from the configuration it read at its own import: a script that imported numba before
parsph would decorate parsph's kernels with the source tree's __pycache__ (stale kernels
again), so the configuration is re-read here when numba is already loaded.
"""

import hashlib
import os
import sys
from pathlib import Path

__version__ = "0.1.0"


def _sources_hash():
    digest = hashlib.sha1()
    root = Path(__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:12]


def _numba_cache_dir():
    # the base is remembered in the environment, so that a child process (mpirun, a test's
    # subprocess) that inherits NUMBA_CACHE_DIR = base/hash hashes below the same base
    if "PARSPH_NUMBA_CACHE_BASE" not in os.environ:
        os.environ["PARSPH_NUMBA_CACHE_BASE"] = os.environ.get("NUMBA_CACHE_DIR", "")
    base = os.environ["PARSPH_NUMBA_CACHE_BASE"]
    if not base:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "parsph/numba"
    return str(Path(base) / _sources_hash())


os.environ["NUMBA_CACHE_DIR"] = _numba_cache_dir()
if "numba" in sys.modules:
    sys.modules["numba"].core.config.reload_config()
