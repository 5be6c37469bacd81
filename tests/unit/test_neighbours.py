"""Cell-linked lists against brute force, with periodic images, in id order."""

import numpy as np
import pytest

from parsph.neighbours import Grid, build, neighbour_ids
from parsph.parallel.comm import Comm
from parsph.parallel.decomposition import Slabs
from parsph.parallel.halo import Halo
from parsph.particles import Particles


def brute_force(x, ids, radius, lengths, periodic):
    out = {}
    for a in range(len(x)):
        d = x - x[a]
        for ax in range(3):
            if periodic[ax]:
                d[:, ax] -= lengths[ax] * np.round(d[:, ax] / lengths[ax])
        r2 = np.sum(d * d, axis=1)
        near = np.flatnonzero((r2 < radius * radius) & (np.arange(len(x)) != a))
        out[int(ids[a])] = sorted(int(i) for i in ids[near])
    return out


@pytest.mark.parametrize("dim,periodic", [(2, (False, False, False)), (2, (True, True, False)),
                                          (3, (False, False, False)), (3, (True, False, True))])
def test_cell_list_matches_brute_force(dim, periodic):
    rng = np.random.default_rng(7)
    lo = np.zeros(3)
    hi = np.array([1.0, 0.8, 0.6 if dim == 3 else 0.0])
    n = 600 if dim == 2 else 1500
    x = rng.random((n, 3)) * hi
    ids = rng.permutation(n).astype(np.int64) * 3 + 11  # ids unrelated to row order
    radius = 0.13
    grid = Grid.for_domain(lo, hi, periodic, radius, dim)
    comm = Comm()
    axis = int(np.argmax(hi[:dim]))
    slabs = Slabs(axis, np.array([0, grid.shape[axis]]), periodic[axis], 0, 1)
    halo = Halo(comm, slabs, grid, lo, hi, periodic)
    ps = Particles(n, id=ids, x=x)
    rows = halo.build(ps)
    order, cells = build(grid, rows.x, rows.id)
    rows.permute(order)
    got = neighbour_ids(rows.x, rows.owned, rows.id, cells, radius)
    want = brute_force(x, ids, radius, hi - lo, periodic)
    assert set(got) == set(want)
    for pid, nbrs in got.items():
        assert sorted(nbrs) == want[pid]
        assert len(set(nbrs)) == len(nbrs)
    # within a cell, rows are ordered by id
    for c in range(len(cells.start) - 1):
        seg = rows.id[cells.start[c]:cells.start[c + 1]]
        assert np.all(np.diff(seg) > 0)
    mean = np.mean([len(v) for v in got.values()])
    print(f"{dim}-D periodic={periodic}: {n} particles, mean neighbours {mean:.1f}, all match")
