"""A pytest plugin for the MPI tests: a test that fails on some ranks neither hangs the others
nor passes on rank 0.

After every test each rank joins a non-blocking Allreduce of its failure flag on a
communicator of its own (so that it never matches a collective of the tests). When all ranks
arrive, rank 0's report of a test that failed elsewhere becomes a failure naming those ranks
with their message (only rank 0's output is shown: scripts/rank0-output.sh). When some rank
does not arrive within PARSPH_MPI_GUARD_SECONDS (default 120 s), it is stuck in a collective
that the failed rank left: the ranks that wait write their report to stderr and to
TMPDIR/parsph-mpi-guard-rankN.log and abort the job (MPI_Abort), which ends every rank at
once, instead of the job waiting until the CI's time limit.
"""

import os
import sys
import tempfile
import time

import numpy as np
import pytest
from mpi4py import MPI

# made when the conftest imports this module, on every rank before any test runs (Dup is
# collective: made later by a rank that failed, it would wait for the others)
_comm = MPI.COMM_WORLD.Dup()


def _abort(comm, item, rep, seconds):
    text = (f"rank {comm.rank}: the other ranks did not finish {item.nodeid} within {seconds:g} s "
            f"(a rank failed or hangs); this rank's report: {rep.outcome}\n"
            f"{rep.longreprtext if rep.failed else ''}\n")
    sys.stderr.write(text)
    path = os.path.join(tempfile.gettempdir(), f"parsph-mpi-guard-rank{comm.rank}.log")
    with open(path, "w") as f:
        f.write(text)
    MPI.COMM_WORLD.Abort(1)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    if rep.when != "call" or MPI.COMM_WORLD.size == 1:
        return
    seconds = float(os.environ.get("PARSPH_MPI_GUARD_SECONDS", "120"))
    mine = np.array([1 if rep.failed else 0], dtype=np.int64)
    failed = np.zeros(1, dtype=np.int64)
    req = _comm.Iallreduce(mine, failed, op=MPI.SUM)
    start = time.monotonic()
    while not req.Test():
        if time.monotonic() - start > seconds:
            _abort(_comm, item, rep, seconds)
        time.sleep(0.005)
    if failed[0] == 0:
        return
    # (failed, message) of every rank: a failure's message may be empty
    reports = _comm.gather((rep.failed, rep.longreprtext if rep.failed else ""), root=0)
    if _comm.rank == 0 and not rep.failed:
        ranks = [r for r, (bad, _) in enumerate(reports) if bad]
        rep.outcome = "failed"
        rep.longrepr = f"failed on rank(s) {ranks} (passed on rank 0):\n{reports[ranks[0]][1]}"
