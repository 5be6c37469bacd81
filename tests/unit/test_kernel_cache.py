"""Numba's kernel cache follows the package's sources (parsph/__init__.py), whatever was
imported first."""

import os
import subprocess
import sys

import pytest

PROBE = """
{first}
import parsph
from parsph.physics import forces
print(forces.force_pass.stats.cache_path)
print(os.environ["NUMBA_CACHE_DIR"])
"""


@pytest.mark.parametrize("first", ["", "import numba"], ids=["parsph-first", "numba-first"])
def test_kernels_cache_below_the_sources_hash(tmp_path, first):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    env.pop("PARSPH_NUMBA_CACHE_BASE", None)
    r = subprocess.run([sys.executable, "-c", "import os\n" + PROBE.format(first=first)],
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    cache_path, cache_dir = r.stdout.split()
    assert os.path.dirname(cache_dir) == str(tmp_path)
    # not the source tree's __pycache__, which a change in an inlined module leaves stale
    assert cache_path.startswith(cache_dir), (cache_path, cache_dir)
