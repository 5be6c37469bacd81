"""A lattice of water over a bed of three wall layers, periodic in x and y (12 x 12 spacings),
sorted into rows with the halo's periodic images as a one-rank run makes them: the set-up
of the force-pass tests of the wall function, the shifting and the still water's pressure.
The bed's first row carries the wetted area dx^2 of each particle (parsph.geometry)."""

import numpy as np

from parsph.neighbours import Grid, build
from parsph.parallel.comm import Comm
from parsph.parallel.decomposition import Slabs
from parsph.parallel.halo import Halo
from parsph.particles import FLUID, WALL, Particles, fluid_prefix
from parsph.physics.forces import force_evaluation
from parsph.physics.records import Rates, cells_of, rows_of
from parsph.physics.walls import wall_pass

SIDE = 12  # spacings along x and y


def water_over_bed(dx, layers, velocity=None, moved=None, jitter=0.0, seed=7, wet=None):
    """Rows (sorted, with the periodic images), the cell list and the grid of `layers` fluid
    layers over the bed at rest (rho = 1000 kg/m^3, h = 1.3 dx), the surface free with two
    empty cells above it. velocity(z): u along x of the fluid at height z; moved:
    (particle, displacement) of one particle of the lattice; jitter: every fluid particle
    moved by up to jitter dx along each axis (uniform, seeded by `seed`); wet(x): where the
    lattice has water (default: all over the bed)."""
    lo, hi = np.array([0.0, 0.0, -3 * dx]), np.array([SIDE * dx, SIDE * dx, (layers + 4) * dx])
    c = (np.arange(SIDE) + 0.5) * dx
    z = np.concatenate([-(np.arange(3) + 0.5) * dx, (np.arange(layers) + 0.5) * dx])
    gx, gy, gz = np.meshgrid(c, c, z, indexing="ij")
    x = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])
    if moved is not None:
        x[moved[0]] += moved[1]
    if jitter > 0.0:
        lattice_fluid = np.flatnonzero(x[:, 2] > 0)
        x[lattice_fluid] += np.random.default_rng(seed).uniform(
            -jitter * dx, jitter * dx, (len(lattice_fluid), 3))
    if wet is not None:
        x = x[(x[:, 2] < 0) | wet(x)]
    n = len(x)
    kind = np.where(x[:, 2] < 0, WALL, FLUID).astype(np.uint8)
    v = np.zeros_like(x)
    if velocity is not None:
        v[kind == FLUID, 0] = velocity(x[kind == FLUID, 2])
    first_row = np.abs(x[:, 2] + 0.5 * dx) < 1e-9 * dx
    ps = Particles(n, id=np.arange(n), x=x, v=v, rho=np.full(n, 1000.0),
                   mass=np.full(n, 1000.0 * dx ** 3), kind=kind, area=first_row * dx ** 2)
    periodic = (True, True, False)
    grid = Grid.for_domain(lo, hi, periodic, 2 * 1.3 * dx, 3)
    halo = Halo(Comm(), Slabs(0, np.array([0, grid.shape[0]]), True, 0, 1), grid, lo, hi,
                periodic)
    rows = halo.build(ps)
    order, cells = build(grid, rows.x, rows.id)
    rows.permute(order)
    return rows, cells, grid


def evaluate(rows, cells, model):
    """The rates of one force pass over `rows` (the surface flags start clear)."""
    n = len(rows)
    rates = Rates(np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), rows.nu_t.copy(),
                  np.zeros((n, 3)), np.zeros(n, np.uint8))
    force_evaluation(rows_of(rows), cells, model, rates)
    return rates


def share_walls(rows, cells, grid, model):
    """The wall pass over the owned rows (the wall function's shares, and the generalised
    walls' pressure with model.adami), then its columns copied to the periodic images by
    id, as the halo's late update does."""
    wall_pass(rows_of(rows), cells_of(cells, grid), model, fluid_prefix(rows.kind))
    owner = np.flatnonzero(rows.owned)
    by_id = np.empty(int(rows.id.max()) + 1, dtype=np.int64)
    by_id[rows.id[owner]] = owner
    for name in ("share", "p", "rho", "vw"):
        column = getattr(rows, name)
        column[:] = column[by_id[rows.id]]
