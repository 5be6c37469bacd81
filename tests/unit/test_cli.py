"""Command line and configuration: listing, help, validation errors with exit status 2."""

import os
import subprocess
import sys

import pytest

from parsph.case import load
from parsph.config import ConfigError, resolve

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def parsph(*args, cwd):
    # a bound against a hang, not a timing: the first run of a fresh clone compiles every
    # kernel, which took over 120 s on a busy 2-core machine
    return subprocess.run([sys.executable, "-m", "parsph", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=900)


def test_list_names_every_case(tmp_path):
    r = parsph("--list", cwd=tmp_path)
    assert r.returncode == 0
    for name in ("hydrostatic", "poiseuille", "taylor_green", "dam_break_2d"):
        assert name in r.stdout


def test_case_help_lists_parameters_with_unit_and_range(tmp_path):
    r = parsph("hydrostatic", "--help", cwd=tmp_path)
    assert r.returncode == 0
    assert "depth" in r.stdout and "[m]" in r.stdout and "(0, inf]" in r.stdout
    assert "one of dynamic, adami" in r.stdout


@pytest.mark.parametrize("setting,words", [
    ("nosuch=1", ["unknown parameter", "'nosuch'"]),
    ("depth=-1", ["'depth'", "out of range", "(0, inf]"]),
    ("dim=4", ["'dim'", "one of 2, 3"]),
    ("dx=abc", ["'dx'", "not a number"]),
    ("wall=slippery", ["'wall'", "dynamic, adami"]),
])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, setting, words):
    out = tmp_path / "out"
    r = parsph("hydrostatic", "--set", setting, "--out", str(out), cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    for word in words:
        assert word in r.stderr
    assert not out.exists()


def test_unknown_case_exits_2(tmp_path):
    r = parsph("no_such_case", cwd=tmp_path)
    assert r.returncode == 2
    assert "unknown case" in r.stderr and "hydrostatic" in r.stderr


def test_resolve_types_and_ranges():
    cls = load("hydrostatic")
    p = resolve(cls.Params, {"depth": "0.5", "dim": "3", "wall": "dynamic"})
    assert p.depth == 0.5 and p.dim == 3 and p.wall == "dynamic"
    with pytest.raises(ConfigError, match="out of range"):
        resolve(cls.Params, {"dx": "0"})


def test_a_run_writes_the_output_layout(tmp_path):
    out = tmp_path / "run"
    r = parsph("hydrostatic", "--max-steps", "5", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for rel in ("hydrostatic.xdmf", "config.json", "probes.csv", "diagnostics.csv",
                "snapshots/hydrostatic_00000.h5", "snapshots/hydrostatic_00001.h5"):
        assert (out / rel).exists(), rel
    assert list((out / "checkpoints").glob("*.h5"))
    assert "done:" in r.stderr and "particle-steps/s" in r.stderr


def test_restart_removes_the_temporaries_of_interrupted_writes(tmp_path):
    """A run killed while writing leaves *.tmp files (the XDMF's is hidden); --restart
    latest removes each one once and continues (it failed when a hidden temporary was
    listed twice)."""
    out = tmp_path / "run"
    r = parsph("hydrostatic", "--max-steps", "5", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    planted = [out / ".hydrostatic.xdmf.12345.tmp", out / "snapshots" / "hydrostatic_00009.h5.tmp",
               out / "xdmf" / ".hydrostatic_00009.xmf.12345.tmp", out / "probes.csv.tmp"]
    for path in planted:
        path.parent.mkdir(exist_ok=True)
        path.write_text("cut short")
    r = parsph("hydrostatic", "--max-steps", "8", "--out", str(out), "--restart", "latest",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "restarted from" in r.stderr
    assert not [p for p in planted if p.exists()]
    assert not list(out.rglob("*.tmp"))
