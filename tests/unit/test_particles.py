"""Particles: extract and concatenate move rows without a second copy of the set, and give
the rows that take and a plain concatenation give."""

import numpy as np

from parsph.particles import COLUMNS, STATE, Particles


def random_set(n, seed):
    rng = np.random.default_rng(seed)
    cols = {}
    for name, (dtype, width) in COLUMNS.items():
        shape = (n, 3) if width == 3 else (n,)
        if dtype == np.float64:
            cols[name] = rng.random(shape)
        else:
            cols[name] = rng.integers(0, 200, shape).astype(dtype)
    cols["id"] = rng.permutation(n).astype(np.int64)
    return Particles(n, owned=rng.random(n) < 0.7, **cols)


def test_extract_equals_take_and_consumes():
    ps = random_set(500, 1)
    index = ps.owned.copy()
    want = ps.take(index, STATE)
    got = ps.extract(index, STATE)
    assert len(got) == len(want) == int(index.sum())
    for name in COLUMNS:
        assert np.array_equal(getattr(got, name), getattr(want, name)), name
    assert np.array_equal(got.owned, want.owned)
    # every column of the source is released, the ones not taken as well
    assert all(len(getattr(ps, name)) == 0 for name in COLUMNS)
    assert len(ps) == 0 and ps.n_owned == 0 and len(ps.owned) == 0


def test_concatenate_equals_numpy_and_consumes():
    parts = [random_set(n, seed) for seed, n in enumerate((300, 7, 0, 41))]
    want = {name: np.concatenate([getattr(p, name) for p in parts]) for name in COLUMNS}
    owned = np.concatenate([p.owned for p in parts])
    got = Particles.concatenate(parts)
    assert len(got) == 348
    for name in COLUMNS:
        assert np.array_equal(getattr(got, name), want[name]), name
    assert np.array_equal(got.owned, owned)
    assert all(len(getattr(p, name)) == 0 for p in parts for name in COLUMNS)
    assert all(len(p.owned) == 0 for p in parts)


def test_concatenate_returns_the_first_part_when_the_rest_is_empty():
    first = random_set(20, 3)
    assert Particles.concatenate([first, random_set(0, 4), random_set(0, 5)]) is first
    assert len(first) == 20
