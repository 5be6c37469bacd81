"""Figures from output directories: dam break against the experiment, slab faces."""

import json

import numpy as np

from parsph import api
from parsph.post import balance, dam_break


def test_dam_break_figures_and_metrics(tmp_path):
    out = tmp_path / "db"
    api.run("dam_break", out, max_steps=40, output_every=0.004, probe_every=0.002, dx=0.08)
    result = dam_break.figures(out)
    for name in ("heights.png", "pressures.png", "side_view.png", "metrics.json"):
        assert (out / name).stat().st_size > 1000, name
    m = json.loads((out / "metrics.json").read_text())["db"]
    assert m == result["db"]
    assert abs(m["P1"]["peak_exp_Pa"] - 11239.4) < 1 and abs(m["P1"]["time_exp_s"] - 0.415) < 0.001
    assert 0.18 < m["H1"]["arrival_exp"] < 0.25 and 0.33 < m["H2"]["arrival_exp"] < 0.40
    assert m["H4"]["rms_error_m"] < 0.05  # the reservoir barely drains in 40 steps


def test_balance_figure(tmp_path):
    rows = ["step,time [s],imbalance [-],face0 [m],face1 [m],face2 [m]"]
    for k in range(10):
        rows.append(f"{20 * k},{0.01 * k},{1.0 + 0.01 * k},0.0,{1.5 - 0.05 * k},3.2")
    (tmp_path / "balance.csv").write_text("\n".join(rows) + "\n")
    png = balance.figure(tmp_path)
    assert png.stat().st_size > 1000
    assert np.isclose(np.genfromtxt(tmp_path / "balance.csv", delimiter=",", names=True)["face1_m"][-1], 1.05)
