"""The force pass in bands of rows (a thread each, physics/forces.py) gives the same bits on
any number of bands: each side of a pair is the same code whichever band walks it, and every
row gets its terms in the order of its neighbours. Checked with more bands than threads (a
band is a chunk of the parallel loop, so the bands run one after the other on 1 thread too)
on states with every option of the pass: walls and the lagged strain rate (dam break), the
wall function at the seed's point M, shifting and corrected continuity (channel), dynamic
walls (2-D dam break), periodic slabs (Taylor-Green)."""

import numpy as np
import pytest

from parsph import api
from parsph.particles import FLUID, fluid_prefix
from parsph.physics.bands import pair_sums
from parsph.physics.forces import force_evaluation
from parsph.physics.records import Rates, cells_of, rows_of

STATES = [
    ("dam_break", dict(dx=0.08), 40),
    ("channel", dict(dx=0.1 / 12, lx=1.0, ly=1.0, shifting=0.5, renormalise=True), 20),
    ("dam_break_2d", dict(dx=0.04, les=True, wall="dynamic"), 40),
    ("taylor_green", dict(nx=30, les=True, shifting=0.5), 20),
]


def rates_of(n, nu_t):
    return Rates(np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), nu_t, np.zeros((n, 3)),
                 np.zeros(n, np.uint8))


@pytest.mark.parametrize("case,params,steps", STATES, ids=[s[0] for s in STATES])
def test_same_bits_on_any_number_of_bands(tmp_path, case, params, steps):
    sim = api.run(case, tmp_path / case, max_steps=steps, **params)["sim"]
    ps = sim.ps
    rows, cells = rows_of(ps), cells_of(sim.cells, sim.grid)
    model = sim.model()._replace(strain_in_pass=sim.lagged)
    got = {}
    for bands in (1, 2, 3, 7):
        rates = rates_of(len(ps), np.zeros(len(ps)) if sim.lagged else ps.nu_t.copy())
        force_evaluation(rows, cells, model, rates, bands=bands)
        got[bands] = rates
    o = ps.owned
    fluid = o & (ps.kind == FLUID)
    one = got[1]
    assert np.all(np.isfinite(one.acc[o])) and np.abs(one.acc[fluid]).max() > 0.0
    for bands, rates in got.items():
        for name in Rates._fields:
            assert np.array_equal(getattr(rates, name)[o], getattr(one, name)[o]), (bands, name)
    # the bands: contiguous, none empty, each walk starting at or before its band
    sums = pair_sums(model, cells, ps.kind, fluid_prefix(ps.kind), 3)
    assert sums.bounds[0] == 0 and sums.bounds[-1] == len(ps)
    assert np.all(np.diff(sums.bounds) > 0) and np.all(sums.starts <= sums.bounds[:-1])
    print(f"{case}: {len(ps)} rows, bands {sums.bounds.tolist()}, walks from "
          f"{sums.starts.tolist()}, rings of {sums.window} rows")
