"""Crash-consistent outputs (spawns mpirun): a run killed with SIGKILL between two
checkpoints and continued with --restart latest ends with the tables, snapshots and state
of an uninterrupted run; checkpoints are rotated; `latest` takes the run being continued; a
write that fails on one rank ends every rank with exit 3 and keeps the last checkpoint."""

import csv
import os
import resource
import signal
import subprocess
import time

import numpy as np
import pytest
from jobrun import ENV, MPIRUN, assert_same_state, command, mpirun

from parsph.io import xdmf
from parsph.io.hdf5 import check_checkpoint

CASE = ["dam_break", "--set", "dx=0.08"]
OUTPUTS = ["--checkpoint-every", "0.02", "--output-every", "0.005", "--probe-every", "0.001"]

pytestmark = pytest.mark.skipif(MPIRUN is None, reason="needs mpirun")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def start(tmp_path, out, *args):
    return subprocess.Popen(command(2, *CASE, *args, "--out", str(out)), cwd=tmp_path, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def wait_for(condition, timeout=120):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise TimeoutError("the run did not get there in time")
        time.sleep(0.05)


def last_time(path):
    """Time of the last complete row of a CSV that is being written."""
    try:
        body = [r for r in rows(path)[1:] if r]
        return float(body[-2][0]) if len(body) > 1 else -1.0
    except (OSError, ValueError, IndexError):
        return -1.0


def xdmf_files(path):
    """(time, snapshot file) of every time step the XDMF lists (its reader is checked
    against ParaView's in test_paraview.py)."""
    return [(t, rel) for t, rel, _ in xdmf.read(path)]


def kill_job(p):
    """SIGKILL to every rank and to mpirun (the ranks have process groups of their own)."""
    for pid in rank_pids(p.pid).values():
        os.kill(pid, signal.SIGKILL)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=30)


def test_sigkill_between_checkpoints_then_restart_latest(tmp_path):
    t_end = ["--t-end", "0.1"]
    whole = tmp_path / "whole"
    r = mpirun(2, *CASE, *t_end, *OUTPUTS, "--out", str(whole), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "killed"
    p = start(tmp_path, out, *t_end, *OUTPUTS)
    # killed after its second checkpoint (t = 0.04 s) and 10 ms of probes past it
    wait_for(lambda: len(list((out / "checkpoints").glob("*.h5"))) >= 2
             and last_time(out / "probes.csv") > 0.05)
    kill_job(p)
    before = {name: len(rows(out / name)) for name in ("probes.csv", "diagnostics.csv")}
    ckpt = sorted((out / "checkpoints").glob("*.h5"))[-1]
    r = mpirun(2, *CASE, *t_end, *OUTPUTS, "--out", str(out), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert f"restarted from {ckpt}" in r.stderr
    print(f"killed at t > 0.05 s ({before}); continued from {ckpt.name}")
    # the tables are the uninterrupted run's: no duplicate row, time never runs backwards
    for name, key, cols in (("probes.csv", 0, None), ("diagnostics.csv", 0, slice(0, 9)),
                            ("balance.csv", 0, None)):
        a, b = rows(whole / name), rows(out / name)
        keys = [float(row[key]) for row in b[1:]]
        assert np.all(np.diff(keys) > 0), name
        assert [row[cols] if cols else row for row in a] == \
            [row[cols] if cols else row for row in b], name
        print(f"{name}: {len(b) - 1} rows, as the uninterrupted run's")
    # the XDMF lists exactly the snapshots on disk, at the uninterrupted run's times
    listed = xdmf_files(out / "dam_break.xdmf")
    on_disk = sorted(p.name for p in (out / "snapshots").glob("dam_break_*.h5"))
    assert sorted(os.path.basename(f) for _, f in listed) == on_disk
    assert [t for t, _ in listed] == [t for t, _ in xdmf_files(whole / "dam_break.xdmf")]
    final = sorted((whole / "checkpoints").glob("*.h5"))[-1].name
    assert_same_state(whole / "checkpoints" / final, out / "checkpoints" / final)
    assert not list(out.rglob("*.tmp"))


def test_checkpoints_are_rotated(tmp_path):
    for keep, expect in ((None, 3), ("2", 2), ("0", 6)):
        out = tmp_path / f"keep{keep}"
        extra = ["--keep-checkpoints", keep] if keep else []
        r = mpirun(2, *CASE, "--max-steps", "30", "--checkpoint-every", "0.003", *extra,
                   "--out", str(out), cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        files = sorted(p.name for p in (out / "checkpoints").glob("*.h5"))
        print(f"--keep-checkpoints {keep or '(default)'}: {files}")
        assert len(files) == expect
        assert files[-1] == "dam_break_00000030.h5"


def test_latest_takes_the_run_being_continued(tmp_path):
    out = tmp_path / "run"
    r = mpirun(2, *CASE, "--max-steps", "40", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    # a new run in the same directory: its checkpoint is at step 10, the old one's at 40
    r = mpirun(2, *CASE, "--max-steps", "10", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = mpirun(2, *CASE, "--max-steps", "20", "--out", str(out), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert f"restarted from {out / 'checkpoints' / 'dam_break_00000010.h5'}" in r.stderr
    assert "belongs to another run" in r.stderr
    ref = tmp_path / "ref"
    r = mpirun(2, *CASE, "--max-steps", "20", "--out", str(ref), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    name = "dam_break_00000020.h5"
    assert_same_state(ref / "checkpoints" / name, out / "checkpoints" / name)


def rank_pids(mpirun_pid):
    """{MPI rank: pid} of the ranks that mpirun started."""
    found = subprocess.run(["pgrep", "-P", str(mpirun_pid)], capture_output=True, text=True)
    ranks = {}
    for pid in (int(x) for x in found.stdout.split()):
        env = open(f"/proc/{pid}/environ", "rb").read().split(b"\0")
        for item in env:
            if item.startswith(b"OMPI_COMM_WORLD_RANK="):
                ranks[int(item.split(b"=")[1])] = pid
    return ranks


def test_write_failing_on_one_rank_stops_every_rank(tmp_path):
    out = tmp_path / "run"
    p = start(tmp_path, out, "--t-end", "100", "--checkpoint-every", "0.01")
    wait_for(lambda: len(list((out / "checkpoints").glob("*.h5"))) >= 1)
    ranks = rank_pids(p.pid)
    assert sorted(ranks) == [0, 1], ranks
    good = sorted((out / "checkpoints").glob("*.h5"))
    # rank 1 alone may no longer write past 4 kB in any file: its next write fails (EFBIG)
    resource.prlimit(ranks[1], resource.RLIMIT_FSIZE, (4096, 4096))
    t0 = time.monotonic()
    _, err = p.communicate(timeout=60)
    seconds = time.monotonic() - t0
    line = next(x for x in err.splitlines() if "cannot write" in x)
    print(f"exit {p.returncode} {seconds:.1f} s after the limit: {line.strip()}")
    assert p.returncode == 3
    assert seconds < 20
    assert "rank 1" in line and "File too large" in line and str(out) in line
    # the checkpoints written before are intact, and latest takes the newest of them
    left = sorted((out / "checkpoints").glob("*.h5"))
    assert left and set(left) >= set(good[-1:])
    check_checkpoint(left[-1])
    r = mpirun(2, *CASE, "--max-steps", "1", "--out", str(out), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert f"restarted from {left[-1]}" in r.stderr


@pytest.fixture
def small_disk(tmp_path):
    """A 4 MB tmpfs: room for the first snapshot and a checkpoint or two of the coarse dam
    break (1.3 MB and 1.5 MB), not for all three that the rotation keeps."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(mnt)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=False)


def test_full_disk_stops_every_rank(tmp_path, small_disk):
    out = small_disk / "run"
    t0 = time.monotonic()
    r = mpirun(2, *CASE, "--t-end", "1", "--checkpoint-every", "0.01", "--output-every", "0",
               "--out", str(out), cwd=tmp_path, timeout=120)
    line = next(x for x in r.stderr.splitlines() if "cannot write" in x)
    print(f"exit {r.returncode} after {time.monotonic() - t0:.1f} s: {line.strip()}")
    assert r.returncode == 3
    assert "No space left on device" in line and str(out) in line
    left = sorted((out / "checkpoints").glob("*.h5"))
    assert left
    for path in left:
        check_checkpoint(path)
    print(f"checkpoints left intact: {[p.name for p in left]}")
