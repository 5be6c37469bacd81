"""Checkpoint and restart on any number of ranks, bit for bit; damaged checkpoints."""

import shutil

import h5py
import numpy as np
import pytest
from jobrun import assert_same_state, mpirun

from parsph.io import profiles

CASE = ["dam_break", "--set", "dx=0.08"]
M = 25


def ckpt(out, step, name="dam_break"):
    return out / "checkpoints" / f"{name}_{step:08d}.h5"


@pytest.mark.parametrize("first,second,extra", [
    # by default the eddy viscosity of the next force pass travels in the checkpoint
    (2, 3, []), (3, 1, []), (1, 3, []),
    (2, 3, ["--set", "strain_rate=current"]),
    # nu_T renewed every 4 steps: the split at step 25 falls between two renewals
    (2, 1, ["--set", "strain_every=4"])],
    ids=["2-3", "3-1", "1-3", "2-3-strain-current", "2-1-strain-every-4"])
def test_restart_on_other_rank_count_is_bit_for_bit(tmp_path, first, second, extra):
    split_run_is_whole(tmp_path, CASE + extra, first, second)


def test_restart_with_shifting_is_bit_for_bit(tmp_path):
    """The shifting velocities and free-surface flags of the last evaluation travel in the
    checkpoint (the channel: a free surface, periodic slabs; probes every 0.01 s)."""
    split_run_is_whole(tmp_path, ["channel", "--set", "dx=0.0125", "--set", "lx=2",
                                  "--set", "ly=1", "--set", "perturbation=1",
                                  "--set", "shifting=2"], 2, 3, "channel", probe_rows=2)


def split_run_is_whole(tmp_path, case, first, second, name="dam_break", probe_rows=10):
    whole = tmp_path / "whole"
    r = mpirun(first, *case, "--max-steps", str(2 * M), "--out", str(whole), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    split = tmp_path / "split"
    r = mpirun(first, *case, "--max-steps", str(M), "--out", str(split), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = mpirun(second, *case, "--max-steps", str(2 * M), "--out", str(split),
               "--restart", "latest", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "restarted from" in r.stderr
    assert_same_state(ckpt(whole, 2 * M, name), ckpt(split, 2 * M, name))
    # probes fall on the same times after a restart (the schedule is a grid, not t_restart + k dt)
    a = np.loadtxt(whole / "probes.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(split / "probes.csv", delimiter=",", skiprows=1)
    assert a.shape == b.shape and len(a) >= probe_rows
    # and the same values: a point's sums have the same bits on any number of ranks
    np.testing.assert_array_equal(a, b)
    print(f"{first} ranks x {2 * M} steps == {first} ranks x {M} + {second} ranks x {M}: identical")


def test_truncated_checkpoint_is_detected_and_latest_falls_back(tmp_path):
    out = tmp_path / "run"
    r = mpirun(2, *CASE, "--max-steps", "20", "--checkpoint-every", "0.002", "--out", str(out),
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    files = sorted((out / "checkpoints").glob("*.h5"))
    assert len(files) >= 2
    newest, previous = files[-1], files[-2]
    keep = tmp_path / "copy.h5"
    shutil.copy(newest, keep)
    with open(newest, "r+b") as f:
        f.truncate(newest.stat().st_size // 2)
    r = mpirun(2, *CASE, "--max-steps", "20", "--out", str(out), "--restart", str(newest),
               cwd=tmp_path)
    assert r.returncode == 2
    assert "damaged or truncated" in r.stderr
    r = mpirun(2, *CASE, "--max-steps", "20", "--out", str(out), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert f"skipping checkpoint {newest}" in r.stderr
    assert f"restarted from {previous}" in r.stderr
    # the continued run ends where the lost checkpoint was, with the same state
    assert_same_state(keep, newest)
    with h5py.File(newest) as f:
        assert f.attrs["step"] == 20


@pytest.mark.parametrize("second", [2, 3])
def test_channel_statistics_split_by_restart(tmp_path, second):
    """The channel's running averages (statistics.h5) and its bulk.csv after a restart equal
    those of a whole run bit for bit, on the same rank count and on another (the sums over
    the ranks go column by column of the slab axis: Comm.ordered_sum)."""
    case = ["channel", "--set", "dx=0.008333333333333333", "--set", "lx=2", "--set", "ly=1",
            "--set", "stats_start=0.01"]
    whole, split = tmp_path / "whole", tmp_path / "split"
    r = mpirun(2, *case, "--max-steps", "200", "--out", str(whole), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = mpirun(2, *case, "--max-steps", "100", "--out", str(split), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = mpirun(second, *case, "--max-steps", "200", "--out", str(split), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    a, aa = profiles.read(whole / "statistics.h5")
    b, ab = profiles.read(split / "statistics.h5")
    assert aa["samples"] == ab["samples"] >= 3
    for name in a:
        assert np.array_equal(a[name], b[name], equal_nan=True), name
    for key in ("wall_stress", "u_tau"):
        assert aa[key] == ab[key], key
    ta = np.loadtxt(whole / "bulk.csv", delimiter=",", skiprows=1)
    tb = np.loadtxt(split / "bulk.csv", delimiter=",", skiprows=1)
    assert ta.shape == tb.shape
    np.testing.assert_array_equal(ta, tb)
    print(f"channel statistics, 2 ranks x 200 steps == 2 x 100 + {second} x 100: "
          f"{aa['samples']} samples, u_tau {aa['u_tau']:.6f} m/s")


def test_channel_statistics_new_window_on_restart(tmp_path):
    """A restart with a later stats_start opens a new averaging window there: its statistics
    equal, bit for bit, those of a whole run that started averaging at that time."""
    case = ["channel", "--set", "dx=0.008333333333333333", "--set", "lx=2", "--set", "ly=1"]
    whole, split = tmp_path / "whole", tmp_path / "split"
    # the restart at step 100 (t = 0.031 s at the case's CFL 0.3) comes before the new window
    r = mpirun(2, *case, "--set", "stats_start=0.045", "--max-steps", "200", "--out", str(whole),
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = mpirun(2, *case, "--set", "stats_start=0.01", "--max-steps", "100", "--out", str(split),
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    first = profiles.read(split / "statistics.h5")[1]
    assert first["samples"] >= 1 and first["window"][0] < 0.045
    r = mpirun(2, *case, "--set", "stats_start=0.045", "--max-steps", "200", "--out", str(split),
               "--restart", "latest", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "a new averaging window from t = 0.045 s" in r.stderr
    a, aa = profiles.read(whole / "statistics.h5")
    b, ab = profiles.read(split / "statistics.h5")
    assert aa["samples"] == ab["samples"] >= 2
    assert aa["window"][0] >= 0.045 - 1e-12
    for name in a:
        assert np.array_equal(a[name], b[name], equal_nan=True), name
    for key in ("wall_stress", "u_tau", "window"):
        assert np.array_equal(aa[key], ab[key]), key


def test_restart_refuses_parameters_that_change_the_particles(tmp_path):
    """A restart with another spacing (or anything else that changes the case's particles)
    is refused on every rank with exit 2, naming the parameter; one that keeps them (the
    Smagorinsky constant) is taken."""
    out = tmp_path / "run"
    r = mpirun(2, *CASE, "--max-steps", "5", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = mpirun(2, "dam_break", "--set", "dx=0.07", "--max-steps", "10", "--out", str(out),
               "--restart", "latest", cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "cannot change on a restart" in r.stderr and "'dx' (0.08 -> 0.07)" in r.stderr
    assert not list((out / "checkpoints").glob("*_00000010.h5"))
    r = mpirun(2, *CASE, "--set", "cs=0.1", "--max-steps", "10", "--out", str(out),
               "--restart", "latest", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "restarted from" in r.stderr
    # the changed physics is said once (rank 0), with the values before and after
    assert r.stderr.count("the physics differs from the checkpoint's: cs 0.12 -> 0.1;") == 1
