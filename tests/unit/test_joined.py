"""The rows joined once (parsph/joined.py) are the rows that the concatenations and the
permutation gave: the same rows, in the same order, with the same values."""

import numpy as np

from parsph.joined import Joined
from parsph.particles import COLUMNS, HALO, STATE, Particles, pack, unpack


def random_set(rng, n, first_id, owned=True):
    cols = {}
    for name, (dtype, width) in COLUMNS.items():
        if name == "id":
            cols[name] = first_id + rng.permutation(n)
        elif dtype == np.uint8:
            cols[name] = rng.integers(0, 2, n)
        else:
            cols[name] = rng.standard_normal((n, 3) if width == 3 else n)
    return Particles(n, owned=np.full(n, owned), **cols)


def copy(ps):
    return ps.take(np.arange(len(ps)))


def assert_same(a, b):
    assert len(a) == len(b)
    assert np.array_equal(a.owned, b.owned)
    for name in COLUMNS:
        got, want = getattr(a, name), getattr(b, name)
        assert got.dtype == want.dtype and got.shape == want.shape, name
        assert np.array_equal(got, want), name


def test_joined_equals_concatenate_and_permute():
    """A step's path (the old set's owned rows kept where they are, some leaving, migrants
    and halo rows appended, images taken from the joined rows, then sorted) against
    extract, concatenate and permute, on the same random rows."""
    rng = np.random.default_rng(7)
    n, n_halo = 400, 60
    old = random_set(rng, n + n_halo, 0)
    old.owned[rng.choice(n + n_halo, n_halo, replace=False)] = False  # halo rows among them
    migrants = pack(random_set(rng, 25, 10_000), np.arange(25), STATE)  # as they travel
    halo = random_set(rng, 40, 20_000, owned=False)
    away = rng.random(n) < 0.05

    # the former path: every stage a copy
    ref = copy(old).extract(old.owned, STATE)
    ref = Particles.concatenate([ref.extract(~away), unpack(migrants, STATE, True)])
    sent = pack(ref, np.arange(0, len(ref), 7), HALO)
    ref = Particles.concatenate([ref, unpack(pack(halo, np.arange(len(halo)), HALO), HALO, False)])
    img = ref.take(np.arange(3, len(ref), 11))
    img.owned[:] = False
    img.x[:, 1] += 2.5
    ref = Particles.concatenate([ref, img])
    order = np.lexsort((ref.id, np.floor(ref.x[:, 0] * 3)))
    ref.permute(order)

    joined = Joined(old, old.owned, STATE)
    joined = joined.restrict(~away).append([unpack(migrants, STATE, True)])
    assert np.array_equal(pack(joined, np.arange(0, len(joined), 7), HALO), sent)
    joined = joined.append([unpack(pack(halo, np.arange(len(halo)), HALO), HALO, False)])
    img = joined.take(np.arange(3, len(joined), 11))
    img.owned[:] = False
    img.x[:, 1] += 2.5
    joined = joined.append([img])
    assert np.array_equal(joined.x, np.take(ref.x, np.argsort(order), axis=0))
    assert np.array_equal(np.lexsort((joined.id, np.floor(joined.x[:, 0] * 3))), order)
    out = joined.sorted(order)
    assert_same(out, ref)
    # the columns not carried (p, vw, share) read as zero, as after extract(..., STATE)
    assert not np.any(out.p) and not np.any(out.vw) and not np.any(out.share)
    assert len(old.x) == 0  # the old set was consumed column by column


def test_joined_whole_set_is_not_copied():
    """A Joined set of a whole Particles set keeps the set's own positions and gives the set
    itself back."""
    rng = np.random.default_rng(3)
    ps = random_set(rng, 50, 0)
    joined = Joined.of(ps)
    assert joined.x is ps.x and joined.materialise() is ps
    assert Joined.of(joined) is joined
    part = Joined(random_set(rng, 50, 0), np.arange(50) % 3 == 0, STATE)
    assert len(part) == 17 and np.array_equal(part.id, part.take(np.arange(17)).id)
