"""Load balance in the 3-D dam break up to t = 1 s: max/mean owned particles < 1.10 at every
rebalance check (2 ranks; the dam break moves most of the water across the tank)."""

from pathlib import Path

import pytest
from mpi4py import MPI

from parsph import api
from parsph.parallel.comm import Comm

JET = Path(__file__).resolve().parents[1] / "cases" / "jet.py"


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


@pytest.mark.mpi(min_size=2)
@pytest.mark.parametrize("cost", ["particles", "work"])
def test_start_up_generates_each_rank_its_balanced_share(mpi_tmp_path, cost):
    """The faces are balanced on the particles' cost before they are generated: every rank
    generates what it owns after the start-up's balance (nothing migrates), and the owned
    cost is balanced to within one cell column, without a rank ever holding more."""
    comm = MPI.COMM_WORLD
    sim = api.run("dam_break", mpi_tmp_path / f"start_{cost}", max_steps=1, comm=Comm(comm),
                  balance_cost=cost, dx=0.07)["sim"]
    generated, owned = sim.startup_memory[:2]
    rows = comm.allgather((generated, owned))
    load = sim.load(sim.ps.take(sim.ps.owned)).sum()
    loads = comm.allgather(load)
    # one cell column of the tank's cross-section, in cost units (every row costs <= 1)
    column = comm.allreduce(sim.ps.owned.sum()) / sim.grid.shape[sim.slab_axis]
    mean = sum(loads) / len(loads)
    if comm.rank == 0:
        print(f"\nstart-up on {comm.size} ranks ({cost}): rows generated/owned {rows}, loads "
              f"{[round(x) for x in loads]} (mean {mean:.0f}, a column ~{column:.0f})")
    assert all(g == o for g, o in rows)
    assert max(loads) - mean <= column


@pytest.mark.mpi(min_size=2)
def test_outflow_on_a_balance_check_with_the_work_cost(mpi_tmp_path):
    """Rows removed by the outflow on a step that checks the balance by the work of the last
    evaluation leave that work too (the run crashed on the weights' length before): a jet
    through the open end of the domain, the balance checked every step."""
    comm = MPI.COMM_WORLD
    res = api.run(str(JET), mpi_tmp_path / "jet", t_end=0.01, output_every=0.0, probe_every=0.0,
                  comm=Comm(comm), balance_every=1, balance_threshold=1.0, balance_cost="work",
                  outflow=True)
    sim = res["sim"]
    assert sim.outflow_count > 0 and sim.n_global == 64 - sim.outflow_count
    assert len(sim.balance_log) == res["steps"]

