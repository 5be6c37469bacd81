"""The XDMF writer without ParaView: the listing reads back, every grid's view datasets hold
exactly its kind's rows of the snapshot, the shared connectivity grows, views of rewritten
snapshots are renewed, no temporary file is left behind."""

import h5py
import numpy as np

from parsph.io import xdmf
from parsph.io.hdf5 import SNAPSHOT
from parsph.particles import COLUMNS


def fake_snapshot(path, n_fluid, n_wall, seed):
    """A snapshot file laid out as write_snapshot lays it out (fluid rows first)."""
    rng = np.random.default_rng(seed)
    n = n_fluid + n_wall
    with h5py.File(path, "w") as f:
        f.attrs["fluid_particles"] = n_fluid
        g = f.create_group("particles")
        for name, col in SNAPSHOT.items():
            dtype, width = COLUMNS[col]
            shape = (n, width) if width > 1 else (n,)
            g[name] = (rng.random(shape) * 100).astype(dtype)
        g["kind"][...] = np.r_[np.zeros(n_fluid), np.ones(n_wall)].astype(np.uint8)
        return {k: d[...] for k, d in g.items()}


def test_views_listing_and_connectivity(tmp_path):
    (tmp_path / "snapshots").mkdir()
    snaps, data = [], {}
    for k, (nf, nw) in enumerate([(30, 50), (30, 50), (70, 20)]):
        rel = f"snapshots/case_{k:05d}.h5"
        data[rel] = fake_snapshot(tmp_path / rel, nf, nw, k)
        snaps.append((0.1 * k, rel, (nf, nw)))
        xdmf.write(tmp_path / "case.xdmf", snaps)
        largest = max(max(c) for _, _, c in snaps)
        assert xdmf.vertex_count(tmp_path / xdmf.VERTICES) == largest
    assert xdmf.read(tmp_path / "case.xdmf") == [(t, rel, c) for t, rel, c in snaps]
    assert xdmf.read(tmp_path / "case.xdmf", until=0.1) == snaps[:2]
    for t, rel, (nf, nw) in snaps:
        with h5py.File(tmp_path / xdmf.view_name(rel)) as f:
            for block, rows in (("fluid", slice(0, nf)), ("boundary", slice(nf, nf + nw))):
                for name in SNAPSHOT:
                    assert np.array_equal(f[block][name][...], data[rel][name][rows]), name
    with h5py.File(tmp_path / xdmf.VERTICES) as f:
        assert np.array_equal(f["vertices"][...], np.arange(70))
    print("views of", len(snaps), "snapshots match their rows; vertices:", 70)
    left = [p.name for p in tmp_path.rglob("*.tmp")]
    assert not left, left


def test_a_snapshot_written_again_gets_a_new_view(tmp_path):
    """As after a crash between a snapshot and its XDMF update, continued by a restart: the
    snapshot is no longer the newest, its view is renewed all the same."""
    (tmp_path / "snapshots").mkdir()
    rels = [f"snapshots/case_{k:05d}.h5" for k in range(2)]
    for rel in rels:
        fake_snapshot(tmp_path / rel, 10, 5, 0)
    snaps = [(0.0, rels[0], (10, 5)), (0.1, rels[1], (10, 5))]
    xdmf.write(tmp_path / "case.xdmf", snaps)
    new = fake_snapshot(tmp_path / rels[0], 10, 5, 1)
    xdmf.write(tmp_path / "case.xdmf", snaps)
    with h5py.File(tmp_path / xdmf.view_name(rels[0])) as f:
        assert np.array_equal(f["boundary/position"][...], new["position"][10:])
    empty = fake_snapshot(tmp_path / rels[1], 4, 0, 2)  # no walls: no boundary grid
    xdmf.write(tmp_path / "case.xdmf", [snaps[0], (0.1, rels[1], (4, 0))])
    with h5py.File(tmp_path / xdmf.view_name(rels[1])) as f:
        assert list(f) == ["fluid"] and np.array_equal(f["fluid/id"][...], empty["id"])
    grids = [g.get("Name") for g in xdmf.ET.parse(tmp_path / "case.xdmf").iter("Grid")]
    assert grids == ["particles", rels[0], "fluid", "boundary", rels[1], "fluid"]


def test_fields_subset_lists_only_the_datasets_written(tmp_path):
    (tmp_path / "snapshots").mkdir()
    rel = "snapshots/case_00000.h5"
    fake_snapshot(tmp_path / rel, 6, 3, 2)
    xdmf.write(tmp_path / "case.xdmf", [(0.0, rel, (6, 3))], fields={"density"})
    root = xdmf.ET.parse(tmp_path / "case.xdmf").getroot()
    names = {a.get("Name") for a in root.iter("Attribute")}
    assert names == {"density", "id"}
    with h5py.File(tmp_path / xdmf.view_name(rel)) as f:
        assert set(f["fluid"]) == {"position", "density", "id"}
