"""The strain rate taken in the force pass (Physics.strain_rate = "previous") makes the same
sums in the same order as the eddy-viscosity pass of its own: nu_T equal bit for bit on the
same rows, so the one-sweep scheme differs from the two-sweep one only by its lag."""

import numpy as np

from parsph import api
from parsph.particles import FLUID
from parsph.physics.forces import force_evaluation
from parsph.physics.records import Rates, cells_of, rows_of
from parsph.physics.turbulence import eddy_viscosity_pass


def test_force_pass_strain_equals_its_own_sweep(tmp_path):
    # 120 steps of a coarse dam break with the wall function: the front runs along the floor
    sim = api.run("dam_break", tmp_path / "db", max_steps=120, dx=0.08)["sim"]
    ps = sim.ps
    model = sim.model()
    own = np.zeros(len(ps))
    eddy_viscosity_pass(rows_of(ps), cells_of(sim.cells, sim.grid), model, own)
    rates = Rates(np.zeros((len(ps), 3)), np.zeros(len(ps)), np.zeros((len(ps), 3)),
                  np.full(len(ps), np.nan), np.zeros((len(ps), 3)), np.zeros(len(ps), np.uint8))
    cells = cells_of(sim.cells, sim.grid)
    force_evaluation(rows_of(ps), cells, model._replace(strain_in_pass=True), rates)
    fluid = ps.owned & (ps.kind == FLUID)
    print(f"nu_T over {fluid.sum()} fluid rows: max {own[fluid].max():.3e} m^2/s, "
          f"{np.count_nonzero(own[fluid] > 0)} non-zero")
    assert np.count_nonzero(own[fluid] > 0) > 0.5 * fluid.sum()
    assert np.array_equal(rates.nu_t[ps.owned], own[ps.owned])
    assert np.all(rates.nu_t[ps.owned & (ps.kind != FLUID)] == 0.0)
    # the rest of the force pass does not depend on where the strain rate is taken, to the
    # rounding: the pass without the strain sums is compiled apart (forces.switches), and
    # the products that they shared are fused into FMAs there
    plain = Rates(np.zeros((len(ps), 3)), np.zeros(len(ps)), np.zeros((len(ps), 3)), ps.nu_t,
                  np.zeros((len(ps), 3)), np.zeros(len(ps), np.uint8))
    force_evaluation(rows_of(ps), cells_of(sim.cells, sim.grid), model, plain)
    o = ps.owned
    for name in ("acc", "drho"):
        a, b = getattr(plain, name)[o], getattr(rates, name)[o]
        scale = np.abs(a).max()
        print(f"{name}: largest difference {np.abs(a - b).max() / scale:.1e} of the largest value")
        assert np.abs(a - b).max() <= 1e-12 * scale
    # with the bed mixing length (turbulence.py) over the lowest 0.3 m as well
    mixed = model._replace(mixing_depth=0.3)
    smagorinsky = own.copy()
    eddy_viscosity_pass(rows_of(ps), cells, mixed, own)
    force_evaluation(rows_of(ps), cells, mixed._replace(strain_in_pass=True), rates)
    assert np.array_equal(rates.nu_t[ps.owned], own[ps.owned])
    # the same strain rates, a length never shorter than Cs h
    assert np.all(own[fluid] >= smagorinsky[fluid])
    assert np.count_nonzero(own[fluid] > 2.0 * smagorinsky[fluid]) > 0.1 * fluid.sum()


def test_one_sweep_run_stays_close_to_two_sweeps(tmp_path):
    """A lag of one step changes the answer far less than the eddy viscosity itself does
    (which it would not if nu_T were lost between steps)."""
    runs = {}
    for name, extra in (("two", {"strain_rate": "current"}), ("one", {"strain_rate": "previous"}),
                        ("every 4", {"strain_every": 4}), ("laminar", {"les": False})):
        sim = api.run("dam_break", tmp_path / name, max_steps=120, dx=0.08, **extra)["sim"]
        o = sim.ps.owned
        runs[name] = sim.ps.v[o][np.argsort(sim.ps.id[o])]
    lag = np.linalg.norm(runs["one"] - runs["two"]) / np.linalg.norm(runs["two"])
    les = np.linalg.norm(runs["laminar"] - runs["two"]) / np.linalg.norm(runs["two"])
    every = np.linalg.norm(runs["every 4"] - runs["two"]) / np.linalg.norm(runs["two"])
    print(f"velocity after 120 steps, relative L2: one sweep against two {lag:.2e}, "
          f"nu_T renewed every 4 steps {every:.2e}, laminar against LES {les:.2e}")
    assert 0.0 < lag < 0.1 * les
    assert 0.0 < every < 0.1 * les


def test_nu_t_renewed_at_the_multiples_of_strain_every(tmp_path):
    """With strain_every = 4 the pass of the step from 120 to 121 renews nu_T, the next three
    keep it, the one from 124 to 125 renews it again."""
    nu = {}
    for steps in (121, 124, 125):
        sim = api.run("dam_break", tmp_path / str(steps), max_steps=steps, dx=0.08,
                      strain_every=4)["sim"]
        fluid = sim.ps.owned & (sim.ps.kind == FLUID)
        nu[steps] = sim.ps.nu_t[fluid][np.argsort(sim.ps.id[fluid])]
    assert np.count_nonzero(nu[121] > 0) > 0.5 * len(nu[121])
    assert np.array_equal(nu[121], nu[124])
    assert not np.array_equal(nu[124], nu[125])
