"""Collective snapshots on P ranks read back exactly; attributes; the XDMF sidecar."""

import json
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest
from mpi4py import MPI

from parsph import api
from parsph.io import load
from parsph.parallel.comm import Comm

COLUMNS = {"id": "id", "kind": "kind", "position": "x", "velocity": "v", "density": "rho",
           "pressure": "p", "mass": "mass", "nu_t": "nu_t"}


@pytest.mark.mpi(min_size=2)
def test_snapshot_holds_exactly_the_particles_of_the_ranks(mpi_tmp_path):
    comm = MPI.COMM_WORLD
    out = mpi_tmp_path / "db"
    res = api.run("dam_break", out, max_steps=12, output_every=0.001, comm=Comm(comm), dx=0.08)
    sim = res["sim"]
    last = res["snapshots"][-1]
    comm.barrier()
    data = load(last)  # serial h5py, on every rank
    o = sim.ps.owned
    order = np.argsort(data["id"])
    ids = sim.ps.id[o]
    rows = order[np.searchsorted(data["id"][order], ids)]
    assert np.array_equal(data["id"][rows], ids)
    sim.refresh_pressure()
    for dset, col in COLUMNS.items():
        assert np.array_equal(data[dset][rows], getattr(sim.ps, col)[o]), dset
    assert comm.allreduce(int(o.sum())) == len(data["id"]) == sim.n_global
    assert len(np.unique(data["id"])) == len(data["id"])
    a = data["attrs"]
    assert a["case"] == "dam_break" and a["dim"] == 3 and a["step"] == 12
    assert a["time"] == sim.t and a["dt"] == sim.dt and a["version"]
    assert a["parameters"]["case"]["dx"] == 0.08
    with h5py.File(last) as f:
        assert f["particles/id"].dtype == np.int64 and f["particles/kind"].dtype == np.uint8
        assert f["particles/position"].shape == (sim.n_global, 3)
        assert json.loads(f.attrs["parameters"])["ranks"] == comm.size


@pytest.mark.mpi(min_size=2)
def test_xdmf_names_every_snapshot_with_matching_dimensions(mpi_tmp_path):
    comm = MPI.COMM_WORLD
    out = mpi_tmp_path / "tg"
    res = api.run("taylor_green", out, max_steps=20, output_every=0.002, comm=Comm(comm), nx=20)
    comm.barrier()
    root = ET.parse(out / "taylor_green.xdmf").getroot()
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    files = sorted(p.name for p in (out / "snapshots").glob("*.h5"))
    assert [g.get("Name").split("/")[-1] for g in grids] == files
    assert len(files) == len(res["snapshots"]) >= 3
    times = [float(g.find("Time").get("Value")) for g in grids]
    assert times == sorted(times)
    for g in grids:
        for item in g.iter("DataItem"):
            fname, dset = item.text.split(":")
            with h5py.File(out / fname) as f:
                dims = tuple(int(d) for d in item.get("Dimensions").split())
                assert f[dset].shape == dims, (fname, dset)
