"""jobs/slurm.sh under a real Slurm (Debian's 22.05 on this machine, one node with 2 CPUs:
tests/jobs/slurmlocal.py): a chain of allocations, each ended by the time limit, equals an
uninterrupted run bit for bit. Also: a rank gets the CPUs of its threads, and the job scripts
are shellcheck-clean.

The chain runs the 3-D dam break at dx = 0.06 m on 1 node x 2 ranks x 1 thread, with a time
limit of 1 minute per allocation and SIGUSR1 15 s (to 45 s: slurmctld checks every 30 s)
before it. Its first allocation is killed by the limit without a checkpoint at the end: its
ranks block SIGUSR1 and SIGTERM (tests/jobs/slurm_rank.sh, the LAUNCHER). In the next three,
rank 1 leaves 5 s after rank 0 when parsph stops at a checkpoint. The fifth ends the run
soon after its start, at the next point of the checkpoint grid, so that the chain has five
allocations whatever the speed of the machine (each lasts what Slurm's clock says: how far
it gets depends on the CPU it has). The uninterrupted run of the same case runs beside the
chain and is compared at the chain's last step. About 3 minutes: 60-90 s for the first
allocation, 30 s for each of the next three, a few seconds for the last.
"""

import csv
import math
import os
import pwd
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from jobrun import ENV, MPIRUN, assert_same_state, command
from slurmlocal import LocalSlurm, Unavailable

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "jobs" / "slurm.sh"
RANK = Path(__file__).resolve().parent / "slurm_rank.sh"
CHECKPOINT_EVERY = 0.02
# t_end beyond reach: the fifth allocation ends the run soon after its start (FINAL_AT)
ARGS = f"--set dx=0.06 --t-end 20 --checkpoint-every {CHECKPOINT_EVERY}"
KEEP = 3  # parsph's default --keep-checkpoints
FINAL_AT = 5


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    cluster = LocalSlurm(tmp_path_factory.mktemp("slurm"))
    try:
        cluster.start()
    except Unavailable as e:
        pytest.skip(f"no Slurm: {e}")
    try:
        yield cluster
    finally:
        cluster.stop()


def numba_cache():
    """Where jobs/slurm.sh puts the numba cache by default."""
    user = pwd.getpwuid(os.getuid()).pw_name
    return Path(os.environ.get("TMPDIR", "/tmp")) / f"parsph-numba-{user}"


# settings of jobs/slurm.sh (and of tests/jobs/slurm_rank.sh) that the test's environment
# must not give unless the test does; NUMBA_CACHE_DIR: the script's default, local scratch
SETTINGS = ["CASE", "ARGS", "OUT", "NODES", "RANKS_PER_NODE", "THREADS", "WALLTIME",
            "SIGNAL_LEAD", "SBATCH_OPTS", "JOB_NAME", "REPO", "VENV", "LAUNCHER",
            "NUMBA_CACHE_DIR", "PARSPH_CHAIN", "DEAF_AT", "LATE_S", "FINAL_AT"]


def submit(slurm, cwd, **settings):
    """`bash jobs/slurm.sh` with these settings in its environment."""
    env = {k: v for k, v in {**slurm.env, **ENV}.items() if k not in SETTINGS}
    env.update({k: str(v) for k, v in settings.items()})
    r = subprocess.run(["bash", str(SCRIPT)], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert "submitted job" in r.stderr, r.stderr
    return r


def read_chain(out):
    """[{job, from, next, end (status), killed, sigterm, start, end_time}] from OUT/chain.log,
    in the order the allocations started."""
    jobs, order = {}, []
    for line in (out / "chain.log").read_text().splitlines():
        _, _, job, event, *rest = line.split()
        j = jobs.setdefault(job, {"job": job, "end": None, "sigterm": False, "killed": False})
        if event == "start:":
            order.append(job)
            j["from"] = rest[0].removeprefix("from=")
            j["next"] = rest[1].removeprefix("next=")
            j["start"] = line[:19]
        elif event == "end:":
            j["end"] = int(rest[0].removeprefix("status="))
            j["killed"] = rest[1].startswith("killed")
            j["end_time"] = line[:19]
        elif event == "SIGTERM":
            j["sigterm"] = True
    return [jobs[j] for j in order]


def wait_chain(slurm, out, timeout, meanwhile=lambda: None):
    """Until an allocation ends with status 0 (returns the chain), or the chain stops, or the
    time is up; meanwhile() every second."""
    log = out / "chain.log"
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        meanwhile()
        if log.exists():
            chain = read_chain(out)
            if any(a["end"] == 0 for a in chain):
                return chain
            if "chain stopped" in log.read_text() or any(
                    a["end"] not in (None, 4) and not a["killed"] for a in chain):
                pytest.fail("the chain stopped:\n" + log.read_text())
        time.sleep(1)
    pytest.fail(f"no end of the chain in {timeout} s:\n"
                + (log.read_text() if log.exists() else "no chain.log")
                + "\n" + slurm.run(["squeue"]).stdout)


def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.reader(f)][1:]


def step(path):
    return int(path.stem.rsplit("_", 1)[1])


def prune(ref, out):
    """Remove the uninterrupted run's checkpoints (2.7 MB each) before the chain's newest:
    the chain ends after it."""
    mine = sorted((out / "checkpoints").glob("*.h5"))
    if mine:
        for c in (ref / "checkpoints").glob("*.h5"):
            if step(c) < step(mine[-1]):
                c.unlink(missing_ok=True)


def seconds(a, b):
    return (np.datetime64(b) - np.datetime64(a)) / np.timedelta64(1, "s")


def test_ranks_get_the_cpus_of_their_threads(slurm, tmp_path):
    """1 rank x 2 threads: the rank's CPU mask holds 2 CPUs (srun is given --cpus-per-task,
    SRUN_CPUS_PER_TASK is set) and numba runs 2 threads; a run that ends with status 0
    cancels the successor it submitted. The probe launcher runs parsph after its line: an
    allocation whose srun returns 0 without a checkpoint written is a failed launch."""
    probe = tmp_path / "probe.sh"
    probe.write_text("#!/bin/bash\n"
                     "echo \"probe: $(grep Cpus_allowed_list /proc/self/status)"
                     " NUMBA_NUM_THREADS=$NUMBA_NUM_THREADS"
                     " SRUN_CPUS_PER_TASK=$SRUN_CPUS_PER_TASK NUMBA_CACHE_DIR=$NUMBA_CACHE_DIR\"\n"
                     'exec "$@"\n')
    out = tmp_path / "probe"
    submit(slurm, tmp_path, CASE="dam_break", ARGS="--set dx=0.06 --max-steps 1", OUT=out,
           NODES=1, RANKS_PER_NODE=1, THREADS=2, WALLTIME=5, SIGNAL_LEAD=20,
           LAUNCHER=f"bash {probe}", JOB_NAME="parsph-probe")
    chain = wait_chain(slurm, out, 300)  # the first run compiles the kernels
    assert len(chain) == 1 and chain[0]["end"] == 0
    log = (out / f"slurm-{chain[0]['job']}.log").read_text()
    line = next(x for x in log.splitlines() if x.startswith("probe:"))
    cpus = line.split("Cpus_allowed_list:")[1].split()[0]
    assert cpus in ("0-1", "0,1"), line
    assert "NUMBA_NUM_THREADS=2 SRUN_CPUS_PER_TASK=2" in line
    assert f"NUMBA_CACHE_DIR={numba_cache()}" in line
    deadline = time.monotonic() + 20
    while slurm.jobs() and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not slurm.jobs(), "the successor of the last allocation was not cancelled"


def test_a_launch_that_runs_nothing_stops_the_chain(slurm, tmp_path):
    """srun returns 0 when its tasks fail to launch: an allocation whose srun says 0 but
    whose run wrote no checkpoint is a failed launch, not a finished run; it cancels its
    successor and a later submission into the same OUT is not told the run is done."""
    out = tmp_path / "nothing"
    submit(slurm, tmp_path, CASE="dam_break", ARGS="--set dx=0.06", OUT=out, NODES=1,
           RANKS_PER_NODE=1, THREADS=1, WALLTIME=1, SIGNAL_LEAD=0, LAUNCHER="true",
           JOB_NAME="parsph-nothing")
    deadline = time.monotonic() + 60
    while not (out / "chain.log").exists() or " end: " not in (out / "chain.log").read_text():
        assert time.monotonic() < deadline, "no end in chain.log"
        time.sleep(0.5)
    chain = read_chain(out)
    assert len(chain) == 1 and chain[0]["end"] == 3, chain
    assert "launch failed" in (out / "chain.log").read_text()
    deadline = time.monotonic() + 20
    while slurm.jobs() and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not slurm.jobs(), "the successor of the failed launch was not cancelled"


def test_chain_across_time_limits_equals_uninterrupted_run(slurm, tmp_path):
    if MPIRUN is None:
        pytest.skip("needs mpirun")
    t0 = time.monotonic()
    # the uninterrupted run, beside the chain (it keeps its checkpoints: the one at the
    # chain's end is compared); it compiles the numba kernels into the cache of the chain's
    # ranks before the chain starts
    ref = tmp_path / "ref"
    p = subprocess.Popen(command(2, "dam_break", *ARGS.split(), "--keep-checkpoints", "0",
                                 "--out", str(ref)),
                         cwd=tmp_path, env=dict(ENV, NUMBA_CACHE_DIR=str(numba_cache())),
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 180
        while not (ref / "probes.csv").exists() or len(rows(ref / "probes.csv")) < 2:
            assert p.poll() is None and time.monotonic() < deadline, "the reference run failed"
            time.sleep(0.5)
        out = tmp_path / "chain"
        submit(slurm, tmp_path, CASE="dam_break", ARGS=ARGS, OUT=out, NODES=1, RANKS_PER_NODE=2,
               THREADS=1, WALLTIME=1, SIGNAL_LEAD=15, LAUNCHER=f"bash {RANK}", DEAF_AT=1,
               FINAL_AT=FINAL_AT, LATE_S=5, JOB_NAME="parsph-chain")
        chain = wait_chain(slurm, out, 480, lambda: prune(ref, out))
        final = sorted((out / "checkpoints").glob("*.h5"))[-1]
        deadline = time.monotonic() + 300
        while not (ref / "checkpoints" / final.name).exists():  # renamed once complete
            assert p.poll() is None, (f"the uninterrupted run ended (status {p.returncode}) "
                                      f"without a checkpoint at the chain's end, {final.name}")
            assert time.monotonic() < deadline, f"no {final.name} from the uninterrupted run"
            time.sleep(0.5)
        p.send_signal(signal.SIGUSR1)  # mpirun passes it on: the run stops, status 4
        _, err = p.communicate(timeout=60)
        assert p.returncode == 4, err
        summary = check_chain(slurm, out, ref, chain)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
        for c in (ref / "checkpoints").glob("*.h5"):
            c.unlink()
    print("\n".join(summary))
    print(f"whole test: {time.monotonic() - t0:.0f} s")


def check_chain(slurm, out, ref, chain):
    """The checks of the chain in `out` against the uninterrupted run in `ref`; returns a
    line per allocation."""
    logs = {a["job"]: (out / f"slurm-{a['job']}.log").read_text() for a in chain}
    summary = []
    for k, a in enumerate(chain):
        log = logs[a["job"]]
        reached = re.findall(r"(?:stopped on a signal at|done:) t = ([0-9.e+-]+) s", log)
        end = a.get("end_time") or (chain[k + 1]["start"] if k + 1 < len(chain) else a["start"])
        summary.append(f"job {a['job']}: {seconds(a['start'], end):.0f} s, from {a['from']}, "
                       f"end {a['end']}{' killed' if a['killed'] or a['end'] is None else ''}"
                       + (f", t = {reached[-1]} s" if reached else ""))
        assert "on 2 rank(s)" in log, log  # srun started one MPI job of 2 ranks, not 2 of 1

    # 1. the first allocation was killed by its limit, with SIGKILL: no checkpoint at the end
    first, rest = chain[0], chain[1:]
    log = logs[first["job"]]
    assert log.count("SIGUSR1 and SIGTERM blocked") == 2, log
    assert "DUE TO TIME LIMIT" in log, log
    # the batch shell got SIGTERM too, and lived to log that the next job continues (or not)
    assert first["sigterm"] and (first["end"] is None or first["killed"]), first
    assert "stopped on a signal" not in log and "done:" not in log, log
    assert first["from"] == "new"
    # ... and the next one continued from the last periodic checkpoint (the newest on disk:
    # the first allocation could write no other)
    second = rest[0]
    assert second["from"] != "new"
    t = re.findall(rf"restarted from {out / 'checkpoints' / second['from'].split('/')[-1]} "
                   r"at t = (\S+) s", logs[second["job"]])
    assert t, logs[second["job"]]
    # on the checkpoint grid, within a step after it: t less the grid point at or below it
    # (t % CHECKPOINT_EVERY reads 0.76 % 0.02 as 0.02 - 1e-17; 1e-6 of a grid interval
    # covers the log's 6 printed digits)
    at = float(t[0])
    assert at - math.floor(at / CHECKPOINT_EVERY + 1e-6) * CHECKPOINT_EVERY < 2e-3, at

    # 2. at least three allocations ended on the signal with a checkpoint, each taken up by the
    # next one; rank 1 left 5 s after rank 0, and the step still ended with status 4
    stopped = [a for a in rest if a["end"] == 4]
    assert len(stopped) >= 3, summary
    for a, b in zip(rest, rest[1:]):
        assert a["end"] == 4 and not a["sigterm"], summary  # on SIGUSR1, before the limit
        log = logs[a["job"]]
        ckpt = re.findall(r"stopped on a signal at .* checkpoint (\S+)", log)
        assert ckpt, log
        assert "rank 1: leaving 5 s after the others" in log, log
        assert b["from"] == "checkpoints/" + Path(ckpt[-1]).name, (a, b)
        assert f"restarted from {ckpt[-1]}" in logs[b["job"]]
    assert len(chain) == FINAL_AT and chain[-1]["end"] == 0, summary
    assert re.search(r"final allocation: --t-end \S+", logs[chain[-1]["job"]])

    # 3. the final state is the uninterrupted run's at the same step, bit for bit
    final = sorted((out / "checkpoints").glob("*.h5"))[-1]
    assert_same_state(final, ref / "checkpoints" / final.name)

    # 4. the tables: no duplicate row, time increasing, the uninterrupted run's values up to
    # the chain's end; the diagnostics have a row more where a run stops (parsph writes a
    # snapshot there): at each stop on the signal and at the end
    stops = {int(x) for log in logs.values()
             for x in re.findall(r"stopped on a signal at t = \S+ s, step (\d+)", log)}
    stops.add(step(final))
    for name in ("probes.csv", "diagnostics.csv"):
        a = rows(out / name)
        b = [r for r in rows(ref / name) if float(r[0]) <= float(a[-1][0])]
        t = np.array([float(r[0]) for r in a])
        assert np.all(np.diff(t) > 0), name
        if name == "probes.csv":  # the same times, the values to round-off
            np.testing.assert_array_equal(t, [float(r[0]) for r in b])
            np.testing.assert_allclose(np.array(a, float), np.array(b, float), rtol=1e-9,
                                       atol=1e-9)
        else:  # all but the imbalance and wall-clock columns, as written
            steps = {int(r[1]) for r in b}
            assert {int(r[1]) for r in a} - steps <= stops, name
            assert [r[:8] for r in a if int(r[1]) in steps] == [r[:8] for r in b], name

    # 5. the checkpoints kept to the rotation's count; nothing left in the queue
    assert len(list((out / "checkpoints").glob("*.h5"))) <= KEEP
    assert not list((out / "checkpoints").glob("*.tmp"))
    deadline = time.monotonic() + 20
    while slurm.jobs() and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not slurm.jobs()

    return summary


def shellcheck():
    if shutil.which("shellcheck") is None and os.geteuid() == 0 and shutil.which("apt-get"):
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "install", "-y", "-qq", "shellcheck"], env=env,
                       capture_output=True, timeout=600)
    return shutil.which("shellcheck")


def test_job_scripts_are_shellcheck_clean():
    exe = shellcheck()
    if exe is None:
        pytest.skip("shellcheck cannot be installed here")
    scripts = sorted((REPO / "jobs").glob("*.sh")) + [RANK]
    r = subprocess.run([exe, "-x", *map(str, scripts)], cwd=REPO, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout + r.stderr
