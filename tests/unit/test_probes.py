"""The height gauge on particle lattices with a known answer, over a floor of three wall
layers: a layer at rest reads its depth, a one-particle film reads its thickness, a sheet
above an air gap is not counted, a dry floor reads zero."""

import numpy as np
import pytest

from parsph.kernels import NAMES, sigma
from parsph.particles import FLUID, WALL
from parsph.physics.interpolation import point_sums
from parsph.probes import HeightGauge

DX = 0.04
H = 1.3 * DX


def lattice_z(z_layers):
    """Particles on a DX lattice over |x|, |y| <= 0.3 m at the heights given."""
    side = (np.arange(-7, 8) + 0.5) * DX
    gx, gy, gz = np.meshgrid(side, side, np.asarray(z_layers), indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])


def read(fluid):
    floor = lattice_z(-(np.arange(3) + 0.5) * DX)
    x = np.concatenate([fluid, floor])
    kind = np.concatenate([np.full(len(fluid), FLUID), np.full(len(floor), WALL)])
    gauge = HeightGauge("H", 0.0, 0.0, 0.0, 1.0, 0.25 * DX)
    n = len(x)
    kern = NAMES["wendland"]
    sums = np.zeros((len(gauge.points()), 3, 6))
    # one cell holding every particle: the interpolation then visits all of them
    point_sums(gauge.points(), x, np.zeros((n, 3)), np.full(n, 1000.0), np.zeros(n),
               np.full(n, 1000.0 * DX ** 3), kind.astype(np.uint8),
               np.ones(n, dtype=np.bool_), np.array([0, n], dtype=np.int64),
               np.zeros(3, dtype=np.int64), np.ones(3, dtype=np.int64),
               np.full(3, -10.0), np.full(3, 100.0), 3, H, kern, sigma(kern, 3, H), 0, sums)
    return gauge.values(sums.sum(axis=1))[0]


@pytest.mark.parametrize("layers", [5, 12])
def test_layer_at_rest_reads_its_depth(layers):
    depth = layers * DX
    height = read(lattice_z((np.arange(layers) + 0.5) * DX))
    print(f"depth {depth:.3f} m: gauge {height:.5f} m (error {height - depth:+.5f} m)")
    assert abs(height - depth) < 0.05 * DX


def test_one_particle_film_reads_its_thickness():
    height = read(lattice_z([0.5 * DX]))
    print(f"film of one layer (dx = {DX} m): gauge {height:.5f} m")
    assert abs(height - DX) < 0.1 * DX


def test_sheet_above_an_air_gap_is_not_counted():
    layers = (np.arange(5) + 0.5) * DX
    sheet = layers[-1] + 6 * DX + np.arange(2) * DX
    height = read(lattice_z(np.concatenate([layers, sheet])))
    print(f"5 layers under a sheet 6 dx above: gauge {height:.5f} m")
    assert abs(height - 5 * DX) < 0.05 * DX


def test_dry_bed_reads_the_bed():
    assert read(lattice_z([0.5 + 10 * DX])) == 0.0
