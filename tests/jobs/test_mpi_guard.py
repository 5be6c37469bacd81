"""The MPI tests' guard (tests/mpi/guard.py) under a real mpirun: a test that fails on rank 1
only fails on rank 0's report too, and a rank left waiting in a collective by a rank that
failed ends the job within seconds instead of hanging."""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from jobrun import ENV, MPIRUN

MPI_TESTS = Path(__file__).resolve().parents[1] / "mpi"
ROOT = MPI_TESTS.parents[1]

CONFTEST = f"""import sys
sys.path.insert(0, {str(MPI_TESTS)!r})
from guard import pytest_runtest_makereport  # noqa: F401
"""

ONE_RANK_FAILS = """from mpi4py import MPI
import pytest

@pytest.mark.mpi(min_size=2)
def test_fails_on_rank_1():
    assert MPI.COMM_WORLD.rank != 1, "rank 1 went wrong"

@pytest.mark.mpi(min_size=2)
def test_after_it():
    MPI.COMM_WORLD.barrier()
"""

ONE_RANK_FAILS_OTHERS_WAIT = """from mpi4py import MPI
import pytest

@pytest.mark.mpi(min_size=2)
def test_rank_1_fails_rank_0_waits_for_it():
    comm = MPI.COMM_WORLD
    assert comm.rank != 1, "rank 1 went wrong"
    comm.bcast(None, root=1)
"""


def run(tmp_path, body, seconds):
    (tmp_path / "conftest.py").write_text(CONFTEST)
    (tmp_path / "test_case.py").write_text(body)
    if MPIRUN is None:
        pytest.skip("needs mpirun")
    env = dict(ENV, PARSPH_MPI_GUARD_SECONDS=str(seconds))
    t0 = time.monotonic()
    r = subprocess.run([MPIRUN, "--oversubscribe", "-n", "2", str(ROOT / "scripts" / "rank0-output.sh"),
                        sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--color=no",
                        "--with-mpi", "--rootdir", str(tmp_path), str(tmp_path / "test_case.py")],
                       cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    return r, time.monotonic() - t0


def test_a_failure_on_rank_1_fails_rank_0s_report(tmp_path):
    r, _ = run(tmp_path, ONE_RANK_FAILS, 60)
    print(r.stdout[-1500:])
    assert r.returncode != 0
    assert "failed on rank(s) [1]" in r.stdout and "rank 1 went wrong" in r.stdout
    assert "1 failed, 1 passed" in r.stdout


def test_a_rank_left_waiting_ends_the_job(tmp_path):
    log = Path(tempfile.gettempdir()) / "parsph-mpi-guard-rank1.log"
    log.unlink(missing_ok=True)
    r, took = run(tmp_path, ONE_RANK_FAILS_OTHERS_WAIT, 3)
    print(f"exit {r.returncode} after {took:.1f} s; rank 1's log: {log.read_text()[:300]!r}")
    assert r.returncode != 0
    assert took < 60
    assert "rank 1 went wrong" in log.read_text()
