"""ParaView opens a run's XDMF sidecar, and draws it.

With ParaView 5.11's readers (OpenDataFile's pick Xdmf3ReaderS, Xdmf3ReaderT and the XDMF
(Xdmf2) reader; run in pvpython by paraview_read.py), at every time step of a run: one
block (or piece) for the fluid and one for the wall particles, each with as many point cells
as points and as many points as the snapshot has particles of that kind, the block names
"fluid" and "boundary", and the positions and every point array equal to the snapshot's rows.
Skipped where ParaView is not installed (scripts/bootstrap.sh installs it)."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
from jobrun import ENV, mpirun

from parsph.io import xdmf

PVPYTHON = shutil.which("pvpython")
pytestmark = pytest.mark.skipif(
    PVPYTHON is None, reason="ParaView's pvpython is missing (Debian packages paraview and "
    "python3-paraview, which scripts/bootstrap.sh installs)")
PROBE = Path(__file__).with_name("paraview_read.py")
DAM_BREAK = ["dam_break", "--set", "dx=0.08", "--max-steps", "10", "--output-every", "0.001"]
TAYLOR_GREEN = ["taylor_green", "--set", "nx=20", "--max-steps", "20", "--output-every", "0.002"]
WIDTH = {"position": 3, "velocity": 3}


def parsph(*args, cwd):
    r = subprocess.run([sys.executable, "-m", "parsph", *args], cwd=cwd, env=ENV,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]


def read_with_paraview(path, out):
    """What ParaView's readers give for XDMF file `path`: (report, {reader: arrays})."""
    out.mkdir()
    env = {k: v for k, v in ENV.items() if not k.startswith(("OMPI_", "PMIX_"))}
    r = subprocess.run([PVPYTHON, "--no-mpi", "--disable-registry", str(PROBE), str(path),
                        str(out)], env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    report = json.loads((out / "readers.json").read_text())
    return report, {label: np.load(out / f"{label}.npz") for label in report}


def snapshot(path):
    with h5py.File(path, "r") as f:
        return ({k: d[...] for k, d in f["particles"].items()},
                int(f.attrs["fluid_particles"]), float(f.attrs["time"]))


def check_readers(run, case, report, arrays, fields=None):
    """Every reader, every time step: blocks, counts, names and values as in the snapshots."""
    listed = xdmf.read(run / f"{case}.xdmf")
    files = sorted(p.name for p in (run / "snapshots").glob("*.h5"))
    assert [Path(rel).name for _, rel, _ in listed] == files and len(files) >= 3
    attributes = {"velocity", "density", "pressure", "mass", "nu_t", "id", "kind"}
    if fields is not None:
        attributes &= set(fields) | {"id"}
    assert report["OpenDataFile"]["proxy"] == "Xdmf3ReaderS"
    for label, rep in report.items():
        assert rep["times"] == [t for t, _, _ in listed], label
        for k, ((t, rel, counts), blocks) in enumerate(zip(listed, rep["steps"])):
            data, n_fluid, time = snapshot(run / rel)
            assert time == t and counts[0] == n_fluid and sum(counts) == len(data["id"])
            if "kind" in data:  # a --fields subset may leave it out
                assert (data["kind"][:n_fluid] == 0).all() and (data["kind"][n_fluid:] == 1).all()
            want, start = [], 0
            for name, count in zip(xdmf.BLOCKS, counts):
                if count:
                    want.append((name, start, count))
                start += count
            got = [(b["name"], b["points"], b["cells"]) for b in blocks]
            print(f"{label:13s} t = {t:.6f} s: " + ", ".join(
                f"{name} {p} points {c} cells" for name, p, c in got)
                + f"  (snapshot: fluid {counts[0]}, wall {counts[1]})")
            assert len(blocks) == len(want), (label, k, got)
            for i, (b, (name, lo, count)) in enumerate(zip(blocks, want)):
                where = (label, k, name)
                assert b["points"] == b["cells"] == count, where
                assert b["point_cells"], where
                if label != "OpenDataFile":  # Xdmf3ReaderS gives unnamed pieces
                    assert re.fullmatch(rf"{name}(\[\d+\])?", b["name"]), (where, b["name"])
                assert set(b["arrays"]) == attributes, (where, sorted(b["arrays"]))
                rows = slice(lo, lo + count)
                assert np.array_equal(arrays[label][f"{k}/{i}/points"], data["position"][rows])
                for a in attributes:
                    assert b["arrays"][a] == [count, WIDTH.get(a, 1)], (where, a)
                    assert np.array_equal(arrays[label][f"{k}/{i}/{a}"], data[a][rows]), (where, a)
                if "kind" in attributes:
                    assert (arrays[label][f"{k}/{i}/kind"] == (name != "fluid")).all(), where


@pytest.mark.parametrize("ranks", [1, 2])
def test_dam_break_reads_the_same_in_every_reader(tmp_path, ranks):
    run = tmp_path / "run"
    r = mpirun(ranks, *DAM_BREAK, "--out", str(run), cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    report, arrays = read_with_paraview(run / "dam_break.xdmf", tmp_path / "pv")
    check_readers(run, "dam_break", report, arrays)


def test_taylor_green_2d_has_a_fluid_block_in_the_plane_z_0(tmp_path):
    run = tmp_path / "run"
    r = mpirun(2, *TAYLOR_GREEN, "--out", str(run), cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    report, arrays = read_with_paraview(run / "taylor_green.xdmf", tmp_path / "pv")
    check_readers(run, "taylor_green", report, arrays)
    z = arrays["Xdmf3ReaderT"]["0/0/points"][:, 2]
    print(f"z of the points: {z.min()} .. {z.max()}")
    assert (z == 0).all()


def test_a_field_subset_gives_a_valid_xdmf(tmp_path):
    run = tmp_path / "run"
    parsph(*DAM_BREAK, "--fields", "density,pressure", "--out", str(run), cwd=tmp_path)
    report, arrays = read_with_paraview(run / "dam_break.xdmf", tmp_path / "pv")
    check_readers(run, "dam_break", report, arrays, fields={"density", "pressure"})


def test_view_draws_water_and_walls(tmp_path):
    from parsph.post import view

    try:
        view.check()
    except view.ViewUnavailable as e:
        pytest.skip(str(e))
    run = tmp_path / "run"
    parsph(*DAM_BREAK, "--out", str(run), cwd=tmp_path)
    png, t = view.render(run, time=0.003, size=(640, 360))
    import matplotlib.image

    image = matplotlib.image.imread(png)
    colours = len(np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    white = np.all(image[..., :3] > 0.99, axis=-1).mean()
    print(f"{png.name}: t = {t:.6f} s, {image.shape[1]}x{image.shape[0]} px, {colours} colours, "
          f"{100 * white:.0f} % background")
    assert png == run / "view_0.003s.png" and abs(t - 0.003) < 0.0006
    assert image.shape[:2] == (360, 640)
    assert colours > 50 and white < 0.95
