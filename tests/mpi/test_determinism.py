"""The same answer on P ranks as on one: neighbour lists and whole runs, bit for bit.

Run under mpirun (pytest --with-mpi); every rank also runs the case alone on COMM_SELF and
compares its owned particles with the serial result, by global id."""

import numpy as np
import pytest
from mpi4py import MPI

from parsph import api
from parsph.neighbours import neighbour_ids
from parsph.parallel.comm import Comm


def owned_by_id(sim, col):
    ps = sim.ps
    o = ps.owned
    order = np.argsort(ps.id[o])
    return ps.id[o][order], getattr(ps, col)[o][order]


def compare_with_serial(par, ser):
    ids_p, _ = owned_by_id(par, "x")
    ids_s, _ = owned_by_id(ser, "x")
    pos = np.searchsorted(ids_s, ids_p)
    assert np.array_equal(ids_s[pos], ids_p)
    worst = {}
    for col in ("x", "v", "rho", "nu_t"):
        a = owned_by_id(par, col)[1]
        b = owned_by_id(ser, col)[1][pos]
        worst[col] = float(np.max(np.abs(a - b))) if len(a) else 0.0
    return worst


@pytest.mark.mpi(min_size=2)
@pytest.mark.parametrize("case,params", [
    ("dam_break_2d", dict(dx=0.08, les=True)),
    ("taylor_green", dict(nx=30, les=True)),
])
def test_identical_answers(mpi_tmp_path, tmp_path, case, params):
    comm = MPI.COMM_WORLD
    par = api.run(case, mpi_tmp_path / case, max_steps=50, comm=Comm(comm), **params)["sim"]
    ser = api.run(case, tmp_path / (case + "_serial"), max_steps=50, comm=Comm(MPI.COMM_SELF),
                  **params)["sim"]
    worst = compare_with_serial(par, ser)
    n = comm.allreduce(int(par.ps.owned.sum()))
    worst = {k: comm.allreduce(v, op=MPI.MAX) for k, v in worst.items()}
    if comm.rank == 0:
        print(f"{case} on {comm.size} ranks vs 1, after 50 steps, {n} particles: max |diff| {worst}")
    assert n == ser.n_global
    assert all(v == 0.0 for v in worst.values())
    assert par.t == ser.t and par.step == ser.step == 50


@pytest.mark.mpi(min_size=2)
def test_neighbour_lists_match_serial(mpi_tmp_path, tmp_path):
    comm = MPI.COMM_WORLD
    params = dict(nx=30)
    par = api.run("taylor_green", mpi_tmp_path / "tg", max_steps=3, comm=Comm(comm), **params)["sim"]
    ser = api.run("taylor_green", tmp_path / "tg_serial", max_steps=3, comm=Comm(MPI.COMM_SELF),
                  **params)["sim"]
    radius = 2 * par.phys.h
    got = neighbour_ids(par.ps.x, par.ps.owned, par.ps.id, par.cells, radius)
    want = neighbour_ids(ser.ps.x, ser.ps.owned, ser.ps.id, ser.cells, radius)
    assert got, "every rank owns particles"
    for pid, nbrs in got.items():
        assert nbrs == want[pid]
    total = comm.allreduce(len(got))
    assert total == ser.n_global
