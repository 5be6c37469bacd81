"""The plane averages' Reynolds stresses about each bin's linear mean profile
(parsph.statistics): a bin one spacing thick also holds the mean shear across it."""

from types import SimpleNamespace

import numpy as np

from parsph.particles import FLUID
from parsph.statistics import Averager, PlaneAverages


def reduce(mask, values, groups=None, ngroups=1):
    """Simulation.column_sums on one rank: the rows' values summed per group."""
    out = np.zeros((ngroups, values.shape[1]))
    np.add.at(out, np.zeros(len(values), dtype=np.int64) if groups is None else groups, values)
    return out


def rows(z, u, w):
    n = len(z)
    x = np.column_stack([np.zeros(n), np.zeros(n), z])
    return SimpleNamespace(owned=np.ones(n, dtype=bool), kind=np.full(n, FLUID, np.uint8),
                           mass=np.full(n, 1.0), rho=np.full(n, 1000.0), x=x,
                           v=np.column_stack([u, np.zeros(n), w]), nu_t=np.zeros(n),
                           p=np.zeros(n))


def test_shear_across_a_bin_is_taken_out():
    rng = np.random.default_rng(3)
    spec = PlaneAverages(lo=0.0, hi=1.0, bins=4, start=0.0, every=1.0, wall_area=1.0)
    avg = Averager(spec)
    shear, su, sw, n = 2.0, 0.05, 0.03, 200_000
    for t in range(3):
        z = rng.random(n)
        avg.sample(reduce, rows(z, shear * z + rng.normal(0, su, n), rng.normal(0, sw, n)),
                   float(t))
    prof, _ = avg.profiles()
    width = 0.25
    plain = prof["uu"] / su ** 2
    local = prof["uu_local"] / su ** 2
    expect = 1.0 + (shear * width) ** 2 / 12 / su ** 2  # 9.3: the shear's part is 8.3 of it
    print(f"u'u' / sigma^2: plain {plain.round(3)} (uniform bins: {expect:.3f}), "
          f"about the bins' profiles {local.round(4)}")
    assert np.all(np.abs(plain / expect - 1) < 0.02)
    assert np.all(np.abs(local - 1) < 0.01)
    assert np.all(np.abs(prof["ww_local"] / sw ** 2 - 1) < 0.01)
    assert np.all(np.abs(prof["uw_local"]) < 0.01 * su * sw)


def test_a_layer_at_one_height_keeps_its_stresses():
    # a lattice's layer: every particle of a bin at one height, nothing to take out
    spec = PlaneAverages(lo=0.0, hi=1.0, bins=2, start=0.0, every=1.0, wall_area=1.0)
    avg = Averager(spec)
    z = np.repeat([0.2, 0.7], 50)
    u = np.tile(np.linspace(-1.0, 1.0, 50), 2)
    avg.sample(reduce, rows(z, u, 0.5 * u), 0.0)
    prof, _ = avg.profiles()
    assert np.array_equal(prof["uu_local"], prof["uu"])
    assert np.array_equal(prof["uw_local"], prof["uw"])


def test_a_window_begun_on_an_older_checkpoint_has_no_local_stresses():
    spec = PlaneAverages(lo=0.0, hi=1.0, bins=4, start=0.0, every=1.0, wall_area=1.0)
    avg = Averager(spec)
    avg.restore({"stats_sums": np.ones((4, 10)), "stats_samples": 2,
                 "stats_window": np.array([0.0, 1.0]), "stats_impulse": np.zeros(5)})
    z = np.linspace(0.01, 0.99, 40)
    avg.sample(reduce, rows(z, z, 0.0 * z), 2.0)
    prof, scalars = avg.profiles()
    assert scalars["samples"] == 3 and "uu_local" not in prof
    assert avg.attrs()["stats_local"] == 0 and avg.attrs()["stats_sums"].shape == (4, 15)
    # a new window (a later start) has them again
    later = Averager(PlaneAverages(lo=0.0, hi=1.0, bins=4, start=5.0, every=1.0,
                                   wall_area=1.0))
    later.restore(avg.attrs())
    later.sample(reduce, rows(z, z, 0.0 * z), 5.0)
    assert "uu_local" in later.profiles()[0]
