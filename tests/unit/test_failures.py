"""A run that fails says why and exits with status 3."""

import subprocess
import sys
from pathlib import Path

import numpy as np

JET = Path(__file__).resolve().parents[1] / "cases" / "jet.py"


def test_particle_leaving_the_domain_exits_3(tmp_path):
    r = subprocess.run([sys.executable, "-m", "parsph", str(JET), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120)
    print(r.stderr.strip().splitlines()[-1])
    assert r.returncode == 3
    assert "left the domain" in r.stderr


def test_outflow_removes_the_particles_that_leave_and_counts_them(tmp_path):
    """With the domain's outflow the jet leaves through x = 1: removed, logged, the run goes
    on; the particle count and mass in diagnostics.csv fall by what left."""
    out = tmp_path / "o"
    r = subprocess.run([sys.executable, "-m", "parsph", str(JET), "--out", str(out), "--set",
                        "outflow=true", "--t-end", "0.01", "--output-every", "0.002"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = [s for s in r.stderr.splitlines() if "outflow:" in s]
    print(lines[-1])
    gone = int(lines[-1].rsplit("(", 1)[1].split()[0])
    d = np.genfromtxt(out / "diagnostics.csv", delimiter=",", names=True)
    n, mass = d["particles"], d["mass_kg"]
    assert n[0] == 64 and 0 < gone < 64 and n[-1] == 64 - gone
    assert abs(mass[-1] - mass[0] * (64 - gone) / 64) < 1e-9 * mass[0]
    assert np.all(np.diff(n) <= 0)
