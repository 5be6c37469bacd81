"""SIGUSR1 to mpirun, and SIGTERM to each rank: checkpoint, exit status 4, exact restart."""

import os
import signal
import subprocess
import time

import h5py
import pytest
from jobrun import ENV, MPIRUN, assert_same_state, command, mpirun

CASE = ["dam_break", "--set", "dx=0.08"]


def start_and_signal(tmp_path, out, how):
    if MPIRUN is None:
        pytest.skip("needs mpirun")
    p = subprocess.Popen(command(2, *CASE, "--t-end", "100", "--out", str(out)), cwd=tmp_path,
                         env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = out / "snapshots" / "dam_break_00000.h5"
    deadline = time.monotonic() + 120
    while not first.exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    time.sleep(2.0)  # well into the step loop
    if how == "usr1-mpirun":
        p.send_signal(signal.SIGUSR1)
    else:
        ranks = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True)
        pids = [int(x) for x in ranks.stdout.split()]
        assert len(pids) == 2, ranks.stdout
        for pid in pids:
            os.kill(pid, signal.SIGTERM)
    t0 = time.monotonic()
    _, err = p.communicate(timeout=60)
    return p.returncode, err, time.monotonic() - t0


@pytest.mark.parametrize("how", ["usr1-mpirun", "term-ranks"])
def test_signal_checkpoints_and_restart_is_exact(tmp_path, how):
    out = tmp_path / "run"
    code, err, seconds = start_and_signal(tmp_path, out, how)
    assert code == 4, err
    assert "stopped on a signal" in err
    ckpts = sorted((out / "checkpoints").glob("*.h5"))
    assert ckpts
    with h5py.File(ckpts[-1]) as f:
        stop = int(f.attrs["step"])
    print(f"{how}: exit 4 after {seconds:.1f} s, checkpoint at step {stop}")
    target = stop + 10
    r = mpirun(2, *CASE, "--max-steps", str(target), "--out", str(out), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    ref = tmp_path / "ref"
    r = mpirun(2, *CASE, "--max-steps", str(target), "--out", str(ref), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    name = f"dam_break_{target:08d}.h5"
    assert_same_state(out / "checkpoints" / name, ref / "checkpoints" / name)
