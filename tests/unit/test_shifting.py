"""Particle shifting (parsph/physics/shifting.py) in the force pass: next to a free surface
particles are shifted along it only."""

import numpy as np
from bed import evaluate, water_over_bed

from parsph.kernels import NAMES, sigma
from parsph.particles import FLUID
from parsph.physics.continuity import DDT_NONE
from parsph.physics.records import Model, cells_of

DX = 0.01
LAYERS = 10  # fluid layers over three bed layers, free surface at z = LAYERS dx
A = 2.0
SPEED = 0.5  # m/s, the shifting speed (shift_u)


def water_on_a_bed(moved=None):
    """A lattice of still water (p = 0, g = 0) over a bed, periodic in x and y, its surface
    free; `moved`: (row, displacement) of one fluid particle. Returns the rows (sorted, with
    the halo images), the cells and the model with shifting on."""
    rows, cells, grid = water_over_bed(DX, LAYERS, moved=moved)
    h = 1.3 * DX
    kern = NAMES["wendland"]
    model = Model(dim=3, h=h, kern=kern, sig=sigma(kern, 3, h), nu0=1e-6, rho0=1000.0, c0=20.0,
                  b=1000.0 * 20.0 ** 2 / 7, gamma=7.0, pb=0.0, gx=0.0, gy=0.0, gz=0.0, fx=0.0,
                  fy=0.0, fz=0.0, ddt=DDT_NONE, delta=0.0, adami=False, wall_law=0, dx=DX,
                  p_floor=0.0, wall_sample=0.0, slab_axis=0, wet_sum=0.0, shift_a=A, shift_u=SPEED,
                  renorm=False, cs=0.0, strain_in_pass=False, mixing_depth=0.0,
                  still_depth=0.0)
    return rows, cells_of(cells, grid), model


def test_shift_is_tangential_next_to_the_surface():
    """The first evaluation flags the surface layer (div r below 2.75); with those flags the
    layer under it, whose kernels reach out of the water, is no longer shifted up along its
    concentration gradient, a particle of it moved sideways is still shifted sideways, and
    the rows without a surface neighbour keep their shift."""
    sample = (5 * 12 + 5) * (3 + LAYERS) + 3 + LAYERS - 2  # lattice index (5, 5), second layer
    rows, cells, model = water_on_a_bed(moved=(sample, np.array([0.2 * DX, 0.0, 0.0])))
    fluid = rows.owned & (rows.kind == FLUID)
    top = fluid & (rows.x[:, 2] > (LAYERS - 1) * DX)
    second = fluid & (np.abs(rows.x[:, 2] - (LAYERS - 1.5) * DX) < 1e-9)
    first = evaluate(rows, cells, model)
    assert np.array_equal(first.surface[fluid].astype(bool), top[fluid])
    up = first.shift[second, 2]
    print(f"second layer without the flags: shift up {up.min():.3e}-{up.max():.3e} m/s")
    assert np.all(up > 0.0) and np.all(np.abs(first.shift[top]) == 0.0)
    # the flags of the periodic images are their owners' (as the halo update makes them)
    owner = np.empty(len(rows), dtype=np.int64)
    owner[rows.id[rows.owned]] = np.flatnonzero(rows.owned)
    rows.surface[:] = first.surface[owner[rows.id]]
    then = evaluate(rows, cells, model)
    moved = np.flatnonzero(rows.owned & (rows.id == sample))[0]
    lattice = second.copy()
    lattice[moved] = False
    print(f"with the flags: largest upward shift of the second layer's lattice rows "
          f"{np.abs(then.shift[lattice, 2]).max():.1e} m/s; the moved row's "
          f"{then.shift[moved]} against {first.shift[moved]} m/s")
    assert np.abs(then.shift[lattice, 2]).max() < 1e-12 * up.max()
    assert then.shift[moved, 0] < 0.0
    assert abs(then.shift[moved, 0]) > 0.5 * abs(first.shift[moved, 0])
    near = fluid & (rows.x[:, 2] > (LAYERS - 3) * DX)
    assert np.array_equal(then.shift[fluid & ~near], first.shift[fluid & ~near])
