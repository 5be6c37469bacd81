"""The still water over a flat bed (parsph/physics/still_water.py): the Tait EOS's
hydrostatic profile, and the channel's start an equilibrium of the discrete equations."""

import numpy as np

from parsph import api
from parsph.geometry import still_water_density
from parsph.particles import FLUID
from parsph.physics.eos import tait_pressure
from parsph.physics.forces import force_evaluation
from parsph.physics.records import Rates, cells_of, rows_of
from parsph.physics.still_water import (still_density, still_density_at, still_pressure,
                                        still_pressure_at, still_rows)

RHO0, C0, GAMMA, G, DEPTH = 1000.0, 9.9, 7.0, 9.81, 0.1
B = RHO0 * C0 * C0 / GAMMA


def test_profile_is_the_eos_in_hydrostatic_equilibrium():
    z = np.linspace(0.0, DEPTH, 41)
    p = np.array([still_pressure(zi, DEPTH, RHO0, -G, B, GAMMA) for zi in z])
    rho = np.array([still_density(zi, DEPTH, RHO0, -G, B, GAMMA) for zi in z])
    # the EOS's pressure at rho_s is p_s
    eos = np.array([tait_pressure(r, RHO0, B, GAMMA, 0.0) for r in rho])
    assert np.allclose(eos, p, rtol=1e-12, atol=1e-9)
    # dp_s/dz = -rho_s g, by central differences of the closed form (error O(dz^2))
    dz = 1e-5
    for zi in (0.0, 0.03, 0.07):
        up = still_pressure(zi + dz, DEPTH, RHO0, -G, B, GAMMA)
        down = still_pressure(zi - dz, DEPTH, RHO0, -G, B, GAMMA)
        slope = (up - down) / (2 * dz)
        rs = still_density(zi, DEPTH, RHO0, -G, B, GAMMA)
        assert abs(slope / (-rs * G) - 1.0) < 1e-8, (zi, slope, rs)
    # the surface and above: p_s = 0, rho_s = rho0
    assert p[-1] == 0.0 and rho[-1] == RHO0
    assert still_pressure(2 * DEPTH, DEPTH, RHO0, -G, B, GAMMA) == 0.0
    # the linear p = rho0 g d lies under it by the weight of the compression, about
    # (rho_s - rho0) g d / 2 at the bed
    extra = p[0] - RHO0 * G * DEPTH
    print(f"p_s at the bed {p[0]:.4f} Pa, rho0 g H {RHO0 * G * DEPTH:.4f}, rho_s "
          f"{rho[0]:.4f} kg/m^3")
    assert 0.9 < extra / ((rho[0] - RHO0) * G * DEPTH / 2) < 1.1
    # the cases' numpy form is the same function
    assert np.allclose(still_water_density(DEPTH - z, RHO0, C0, GAMMA, G), rho, rtol=1e-14)


def test_powers_once_a_row_give_the_same_values():
    """still_rows' powers of q, taken by still_pressure_at and still_density_at, are
    still_pressure's and still_density's to the bit, under the surface and above it."""
    z = np.linspace(-0.01, DEPTH + 0.02, 57)
    x = np.zeros((len(z), 3))
    x[:, 2] = z
    p_pow, rho_pow = np.empty(len(z)), np.empty(len(z))
    still_rows(x, 3, DEPTH, RHO0, -G, B, GAMMA, p_pow, rho_pow)
    for zi, pp, rp in zip(z, p_pow, rho_pow):
        assert still_pressure_at(zi, DEPTH, B, pp) == still_pressure(zi, DEPTH, RHO0, -G, B, GAMMA)
        assert still_density_at(RHO0, rp) == still_density(zi, DEPTH, RHO0, -G, B, GAMMA)
    assert still_pressure_at(DEPTH + 0.01, DEPTH, B, p_pow[-1]) == 0.0
    assert still_density_at(RHO0, rho_pow[-1]) == RHO0


def test_channel_start_is_an_equilibrium(tmp_path):
    """From the log-law start over the still water's density the force pass gives no density
    rate (the density diffusion's hydrostatic difference is the still water's) and no
    vertical acceleration (the pressure term sees p - p_s = 0, the walls extrapolate the
    departure from the still water). Measured 1.6e-11 kg/m^3/s and 7e-13 m/s^2; before
    still_water.py the first layer gained 5.745 kg/m^3/s, the others lost 0.76-1.23, and
    the water fell at 0.004-0.08 m/s^2 (H / dx = 12)."""
    # t_end = 0: the start as the runner sets it up (walls, pressure), no step taken
    sim = api.run("channel", tmp_path / "ch", t_end=0.0, dx=0.1 / 12, lx=1.0, ly=1.0,
                  stats_start=100.0)["sim"]
    ps = sim.ps
    model = sim.model()._replace(strain_in_pass=sim.lagged)
    n = len(ps)
    rates = Rates(np.zeros((n, 3)), np.zeros(n), np.zeros((n, 3)), ps.nu_t.copy(),
                  np.zeros((n, 3)), np.zeros(n, np.uint8))
    force_evaluation(rows_of(ps), cells_of(sim.cells, sim.grid), model, rates)
    fluid = ps.owned & (ps.kind == FLUID)
    drho = np.abs(rates.drho[fluid])
    az = np.abs(rates.acc[fluid, 2])
    print(f"max |drho/dt| {drho.max():.3e} kg/m^3/s, max |du_z/dt| {az.max():.3e} m/s^2 over "
          f"{fluid.sum()} fluid particles")
    assert drho.max() < 1e-6
    assert az.max() < 1e-6
