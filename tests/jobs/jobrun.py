"""Helpers of the whole-job tests: each launches `mpirun -n P python -m parsph ...` as a user would."""

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from parsph.io import load

MPIRUN = shutil.which("mpirun")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           NUMBA_NUM_THREADS="1")


def command(n, *args):
    return [MPIRUN, "--oversubscribe", "-n", str(n), sys.executable, "-m", "parsph", *args]


def mpirun(n, *args, cwd, timeout=300):
    if MPIRUN is None:
        pytest.skip("needs mpirun")
    return subprocess.run(command(n, *args), cwd=cwd, env=ENV, capture_output=True, text=True,
                          timeout=timeout)


def by_id(path):
    d = load(path)
    order = np.argsort(d["id"])
    return {k: v[order] for k, v in d.items() if k != "attrs"}, d["attrs"]


def assert_same_state(a, b):
    """Two checkpoints hold the same particles, bit for bit."""
    da, aa = by_id(a)
    db, ab = by_id(b)
    assert aa["step"] == ab["step"] and aa["time"] == ab["time"] and aa["dt"] == ab["dt"]
    for k in da:
        assert np.array_equal(da[k], db[k]), k
