"""Numba's kernel cache follows the package's sources (parsph/__init__.py), whatever was
imported first, and keeps the force pass of every set of switches apart
(parsph/physics/forces.py)."""

import os
import subprocess
import sys

import pytest

PROBE = """
{first}
import parsph
from parsph.physics import forces
print(forces.row_state.stats.cache_path)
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


RUNS = """
import hashlib, logging, tempfile
import numpy as np
from parsph import api
from parsph.physics import forces
from parsph.physics.records import Rates, cells_of, rows_of
logging.disable(logging.INFO)
sim = api.run("taylor_green", tempfile.mkdtemp(), max_steps=5, output_every=100.0, nx=16)["sim"]
ps = sim.ps
rows, cells = rows_of(ps), cells_of(sim.cells, sim.grid)
model = sim.model()
for kern in {order}:
    m = model._replace(kern=kern)  # the same normalisation: only the code differs
    n = len(ps)
    rates = Rates(np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), ps.nu_t.copy(),
                  np.zeros((n, 3)), np.zeros(n, np.uint8))
    forces.force_evaluation(rows, cells, m, rates)
    loop = forces.force_pass_for(m)
    print(kern, hashlib.sha256(rates.acc.tobytes()).hexdigest(), len(loop.stats.cache_hits))
"""


def test_force_passes_of_two_switch_sets_load_as_their_own(tmp_path):
    """Two force passes that differ only in a switch (the kernel's shape, with the same
    normalisation and argument types), on the same state, run in one process and then in the
    other order in a second process, where both come from the disk cache: each gives its own
    rates (a cache entry shared by the two would give both the first one's code)."""
    import parsph
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(parsph.__file__)))

    def run(order):
        r = subprocess.run([sys.executable, "-c", RUNS.format(order=order)], capture_output=True,
                           text=True, timeout=600, cwd=tmp_path, env=env)
        assert r.returncode == 0, r.stderr
        return {int(k): (digest, int(hits)) for k, digest, hits in
                (line.split() for line in r.stdout.splitlines())}
    first = run("(0, 1)")
    second = run("(1, 0)")
    print(first, second)
    assert first[0][0] != first[1][0]
    assert second[0][0] == first[0][0] and second[1][0] == first[1][0]
    assert second[0][1] == 1 and second[1][1] == 1  # the second process loaded both
