"""The still water's pressure in the momentum equation (parsph/physics/momentum.py): taken
out of every pair term with its gradient exact (still_depth), still water is at rest on any
particle arrangement; the whole pressure's pair terms err by the arrangement's error."""

import numpy as np
from bed import evaluate, water_over_bed

from parsph.kernels import NAMES, sigma
from parsph.particles import FLUID
from parsph.physics.continuity import DDT_NONE
from parsph.physics.records import Model, cells_of
from parsph.physics.still_water import still_density, still_pressure

DX = 0.01
LAYERS = 10
G = 9.81


def hydrostatic_disordered():
    """Still water over a bed on a lattice with every fluid particle moved by up to 0.15 dx
    (seeded), p = p_s and rho = rho_s (still_water.py) on every row, walls dynamic."""
    rows, cells, grid = water_over_bed(DX, LAYERS, jitter=0.15, seed=7)
    b = 1000.0 * 20.0 ** 2 / 7
    for a, z in enumerate(rows.x[:, 2]):
        rows.p[a] = still_pressure(z, LAYERS * DX, 1000.0, -G, b, 7.0)
        rows.rho[a] = still_density(z, LAYERS * DX, 1000.0, -G, b, 7.0)
    return rows, cells_of(cells, grid)


def model(still_depth):
    h = 1.3 * DX
    kern = NAMES["wendland"]
    return Model(dim=3, h=h, kern=kern, sig=sigma(kern, 3, h), nu0=1e-6, rho0=1000.0, c0=20.0,
                 b=1000.0 * 20.0 ** 2 / 7, gamma=7.0, pb=0.0, gx=0.0, gy=0.0, gz=-G, fx=0.0,
                 fy=0.0, fz=0.0, ddt=DDT_NONE, delta=0.0, adami=False, wall_law=0, dx=DX,
                 p_floor=0.0, wall_sample=0.0, slab_axis=0, wet_sum=0.0, shift_a=0.0, shift_u=0.0,
                 renorm=False, cs=0.0, strain_in_pass=False, mixing_depth=0.0,
                 still_depth=still_depth)


def test_still_water_is_at_rest_on_a_disordered_arrangement():
    """On a disordered column of still water (p = p_s on every row) the pair terms of the
    subtracted pressure vanish and its exact gradient holds the weight: every fluid row's
    acceleration is nil to rounding, where the whole pressure's pair terms err by the
    arrangement's error (a tenth of g and more); the continuity rates are the same."""
    rows, cells = hydrostatic_disordered()
    depth = LAYERS * DX
    whole = evaluate(rows, cells, model(0.0))
    exact = evaluate(rows, cells, model(depth))
    fluid = rows.owned & (rows.kind == FLUID)
    bulk = fluid & (rows.x[:, 2] > 3 * DX) & (rows.x[:, 2] < (LAYERS - 3) * DX)
    err_whole = np.abs(whole.acc[bulk]).max()
    err_exact = np.abs(exact.acc[fluid]).max()
    print(f"still water, disordered: |a| up to {err_whole:.3f} m/s^2 in the bulk with the "
          f"whole pressure, {err_exact:.2e} m/s^2 on every fluid row with p_s taken out")
    assert err_whole > 0.1 * G  # the arrangement's error is there
    assert err_exact < 1e-9 * G
    assert np.array_equal(exact.drho, whole.drho)
