"""Failure without hangs on several ranks (spawns mpirun): a rank that raises brings the
whole job down with a non-zero status within 10 s; too many ranks is bad input (exit 2)."""

import os
import shutil
import subprocess
import sys
import textwrap
import time

import pytest

MPIRUN = shutil.which("mpirun")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")

pytestmark = pytest.mark.skipif(MPIRUN is None, reason="needs mpirun")

# A case whose particle generation fails on the upper slab only, i.e. on the last rank,
# while rank 0 goes on into the set-up's collectives.
FAULTY = textwrap.dedent('''
    """Fails to generate its particles on the last slab (a test of failure handling)."""
    from dataclasses import dataclass

    import numpy as np

    from parsph.case import Case, Domain, Initial
    from parsph.config import param
    from parsph.geometry import lattice
    from parsph.physics.model import Physics


    @dataclass
    class Params:
        dx: float = param(0.05, "m", lo=0.0, lo_open=True)
        t_end: float = param(1.0, "s", lo=0.0)


    class Faulty(Case):
        Params = Params

        def physics(self):
            return Physics(dim=2, dx=self.p.dx, c0=10.0)

        def domain(self):
            return Domain((0.0, 0.0, 0.0), (2.0, 1.0, 0.0))

        def particles(self, region=None):
            if region is not None and region.lo > 0:
                raise OSError("the mesh file of the upper slab cannot be read")
            pts = lattice((0.0, 0.0, 0.0), (2.0, 1.0, 0.0), self.p.dx, 2, region)
            n = len(pts.x)
            return Initial(id=pts.index, x=pts.x, v=np.zeros_like(pts.x), rho=np.full(n, 1000.0),
                           mass=np.full(n, 2.5), kind=np.zeros(n, dtype=np.uint8))
''')


def mpirun(n, *args, cwd):
    t0 = time.monotonic()
    r = subprocess.run([MPIRUN, "--oversubscribe", "-n", str(n), sys.executable, "-m", "parsph",
                        *args], cwd=cwd, env=ENV, capture_output=True, text=True, timeout=60)
    return r, time.monotonic() - t0


def test_a_raising_rank_stops_every_rank(tmp_path):
    (tmp_path / "faulty.py").write_text(FAULTY)
    r, seconds = mpirun(2, str(tmp_path / "faulty.py"), "--out", str(tmp_path / "o"), cwd=tmp_path)
    print(f"job exit status {r.returncode} after {seconds:.1f} s")
    assert r.returncode != 0
    assert "cannot be read" in r.stderr and "rank 1" in r.stderr
    assert seconds < 10


def test_too_many_ranks_is_bad_input(tmp_path):
    # taylor_green at nx = 8: the 1 m period holds 3 cells of one kernel support
    r, _ = mpirun(4, "taylor_green", "--set", "nx=8", "--out", str(tmp_path / "o"), cwd=tmp_path)
    print(r.stderr.strip().splitlines()[-1])
    assert r.returncode == 2
    assert "run on at most 3 ranks" in r.stderr
    assert r.stderr.count("bad input") == 1  # said once, by rank 0
    assert not (tmp_path / "o").exists()
