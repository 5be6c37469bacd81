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
    """Per snapshot a spatial collection of Uniform grids; every HDF DataItem has the shape of
    its dataset; a HyperSlab stays inside its dataset; a grid's virtual datasets map exactly
    its kind's rows of the snapshot."""
    comm = MPI.COMM_WORLD
    out = mpi_tmp_path / "db"
    res = api.run("dam_break", out, max_steps=8, output_every=0.001, comm=Comm(comm), dx=0.08)
    comm.barrier()
    root = ET.parse(out / "dam_break.xdmf").getroot()
    steps = root.find("Domain/Grid").findall("Grid")
    files = sorted(p.name for p in (out / "snapshots").glob("*.h5"))
    assert [g.get("Name").split("/")[-1] for g in steps] == files
    assert len(files) == len(res["snapshots"]) >= 3
    times = [float(g.find("Time").get("Value")) for g in steps]
    assert times == sorted(times)
    for step in steps:
        assert step.get("CollectionType") == "Spatial"
        with h5py.File(out / step.get("Name")) as f:
            n = f["particles/id"].shape[0]
            n_fluid = int(f.attrs["fluid_particles"])
            assert (f["particles/kind"][:n_fluid] == 0).all()
            assert (f["particles/kind"][n_fluid:] == 1).all()
        rows = {"fluid": (0, n_fluid), "boundary": (n_fluid, n)}
        grids = step.findall("Grid")
        assert [g.get("Name") for g in grids] == [k for k, (a, b) in rows.items() if b > a]
        for g in grids:
            lo, hi = rows[g.get("Name")]
            assert int(g.find("Topology").get("NumberOfElements")) == hi - lo
            for item in g.iter("DataItem"):
                dims = tuple(int(d) for d in item.get("Dimensions").split())
                if item.get("ItemType") == "HyperSlab":
                    start, stride, count = (int(v) for v in item[0].text.split())
                    assert (stride, count) == (1, dims[0]) and start + count <= int(item[1].get(
                        "Dimensions")), item[1].text
                if item.get("Format") != "HDF":
                    continue
                fname, dset = item.text.split(":")
                with h5py.File(out / fname) as f:
                    assert f[dset].shape == dims, (fname, dset)
                    if f[dset].is_virtual:
                        (src,) = f[dset].virtual_sources()
                        first, last = src.src_space.get_select_bounds()
                        source = ((out / fname).parent / src.file_name).resolve()
                        assert source == (out / step.get("Name")).resolve()
                        assert src.dset_name == "/particles/" + dset.split("/")[-1]
                        assert (first[0], last[0] + 1) == (lo, hi), (fname, dset)
