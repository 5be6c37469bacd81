"""Smagorinsky model: nu_T = (Cs h)^2 |gamma| for a linear shear, with the bed mixing length
nu_T = max((Cs h)^2, (kappa y)^2 (1 - y/H)) |gamma|; Cs = 0 equals laminar."""

import math

import numpy as np

from parsph import api
from parsph.geometry import lattice
from parsph.kernels import NAMES, sigma
from parsph.neighbours import Grid, build
from parsph.parallel.comm import Comm
from parsph.parallel.decomposition import Slabs
from parsph.parallel.halo import Halo
from parsph.particles import Particles
from parsph.physics.continuity import DDT_NONE
from parsph.physics.records import Model, cells_of, rows_of
from parsph.physics.turbulence import eddy_viscosity_pass
from parsph.physics.wall_function import KAPPA, WALL_LAW_OFF


def shear_eddy_viscosity(dx, h, cs, gamma, mixing_depth):
    """Rows of a 2-D lattice 0.3 x 0.3 m in the shear u = gamma y, with the nu_T of
    eddy_viscosity_pass, and the mask of the rows three smoothing lengths from every edge."""
    lo, hi = np.zeros(3), np.array([0.3, 0.3, 0.0])
    x = lattice(lo, hi, dx, 2).x
    v = np.zeros_like(x)
    v[:, 0] = gamma * x[:, 1]
    n = len(x)
    ps = Particles(n, id=np.arange(n), x=x, v=v, rho=np.full(n, 1000.0),
                   mass=np.full(n, 1000.0 * dx * dx))
    grid = Grid.for_domain(lo, hi, (False, False, False), 2 * h, 2)
    halo = Halo(Comm(), Slabs(0, np.array([0, grid.shape[0]]), False, 0, 1), grid, lo, hi,
                (False, False, False))
    rows = halo.build(ps)
    order, cells = build(grid, rows.x, rows.id)
    rows.permute(order)
    kern = NAMES["wendland"]
    model = Model(dim=2, h=h, kern=kern, sig=sigma(kern, 2, h), nu0=1e-6, rho0=1000.0,
                  c0=20.0, b=1000.0 * 20.0 ** 2 / 7, gamma=7.0, pb=0.0, gx=0.0, gy=0.0, gz=0.0, fx=0.0,
                  fy=0.0, fz=0.0,
                  ddt=DDT_NONE, delta=0.0, adami=False, wall_law=WALL_LAW_OFF, dx=dx, p_floor=0.0,
                  wall_sample=0.0, slab_axis=0, wet_sum=0.0, shift_a=0.0, shift_u=0.0, renorm=False, cs=cs, strain_in_pass=False,
                  mixing_depth=mixing_depth, still_depth=0.0)
    eddy_viscosity_pass(rows_of(rows), cells_of(cells, grid), model, rows.nu_t)
    interior = np.all((rows.x[:, :2] > 3 * h) & (rows.x[:, :2] < 0.3 - 3 * h), axis=1)
    return rows, interior


def test_eddy_viscosity_of_linear_shear():
    dx, h, cs, gamma = 0.01, 0.013, 0.12, 3.0
    rows, interior = shear_eddy_viscosity(dx, h, cs, gamma, 0.0)
    expected = (cs * h) ** 2 * gamma
    err = np.max(np.abs(rows.nu_t[interior] / expected - 1))
    print(f"linear shear: nu_T = {rows.nu_t[interior].mean():.6e} m^2/s, expected "
          f"{expected:.6e}, max relative error {err:.2e} over {interior.sum()} particles")
    assert err <= 0.01


def test_bed_mixing_length_of_linear_shear():
    """The larger of Cs h and kappa y sqrt(1 - y/H), H = 0.3 m (the lattice's height): in the
    interior (y from 0.039 to 0.261 m) the mixing length's parabola, 120-930 times Cs h's."""
    dx, h, cs, gamma, depth = 0.01, 0.013, 0.12, 3.0, 0.3
    rows, interior = shear_eddy_viscosity(dx, h, cs, gamma, depth)
    y = rows.x[interior, 1]
    expected = np.maximum((cs * h) ** 2, (KAPPA * y) ** 2 * (1.0 - y / depth)) * gamma
    err = np.max(np.abs(rows.nu_t[interior] / expected - 1))
    print(f"linear shear with the bed mixing length: nu_T {rows.nu_t[interior].min():.3e} .. "
          f"{rows.nu_t[interior].max():.3e} m^2/s, max relative error {err:.2e} against "
          f"max((Cs h)^2, (kappa y)^2 (1 - y/H)) gamma over {interior.sum()} particles")
    assert err <= 0.01
    assert rows.nu_t[interior].max() > 100 * (cs * h) ** 2 * gamma


def test_cs_zero_equals_laminar(tmp_path):
    a = api.run("dam_break_2d", tmp_path / "les", max_steps=40, les=True, cs=0.0, dx=0.08)["sim"]
    b = api.run("dam_break_2d", tmp_path / "lam", max_steps=40, les=False, dx=0.08)["sim"]
    ia, ib = np.argsort(a.ps.id[a.ps.owned]), np.argsort(b.ps.id[b.ps.owned])
    # to the rounding: the laminar run's force pass is compiled without the strain-rate sums
    # (physics/forces.py, switches), which fuses the products they shared into FMAs
    for col, scale in (("x", 1.0), ("v", 1.0), ("rho", 1000.0)):
        va = getattr(a.ps, col)[a.ps.owned][ia]
        vb = getattr(b.ps, col)[b.ps.owned][ib]
        print(f"{col}: largest difference {np.abs(va - vb).max():.1e}")
        assert np.abs(va - vb).max() <= 1e-12 * scale, col
    assert a.step == b.step == 40
    print("LES with Cs = 0: positions, velocities and densities equal the laminar run's to the "
          "rounding")


def test_les_switches_on_eddy_viscosity(tmp_path):
    sim = api.run("dam_break_2d", tmp_path / "les", max_steps=40, les=True, cs=0.12, dx=0.08)["sim"]
    nut = sim.ps.nu_t[sim.ps.owned & (sim.ps.kind == 0)]
    print(f"dam break with LES: max nu_T = {nut.max():.3e} m^2/s")
    assert nut.max() > 0.0 and math.isfinite(nut.max())
