"""Load balance in the 3-D dam break up to t = 1 s: max/mean owned particles < 1.10 at every
rebalance check (2 ranks; the dam break moves most of the water across the tank)."""

import pytest
from mpi4py import MPI

from parsph import api
from parsph.parallel.comm import Comm


@pytest.mark.mpi(min_size=2)
def test_dam_break_load_stays_balanced(mpi_tmp_path):
    comm = MPI.COMM_WORLD
    if comm.size != 2:
        pytest.skip("measured on 2 ranks (a 1 s run)")
    res = api.run("dam_break", mpi_tmp_path / "db", t_end=1.0, output_every=0.0, probe_every=0.05,
                  comm=Comm(comm), dx=0.07)
    log = res["sim"].balance_log
    worst = max(entry[2] for entry in log)
    if comm.rank == 0:
        faces = res["sim"].slabs.faces.tolist()
        print(f"\ndam break to t = 1 s on 2 ranks: {len(log)} checks, worst max/mean {worst:.4f}, "
              f"final faces {faces}")
    assert len(log) > 10
    assert worst < 1.10
