"""Log-law wall function (parsph/physics/wall_function.py): the friction velocity solves the
log law (and the sublayer law), and in the force pass a uniform stream over a wall feels
the stress rho u_tau^2 per unit area, against the stream, with nothing along the normal."""

import math

import numpy as np
from bed import SIDE, water_over_bed

from parsph.kernels import NAMES, dw, sigma
from parsph.particles import FLUID, WALL
from parsph.physics.continuity import DDT_NONE
from parsph.physics.forces import force_evaluation
from parsph.physics.records import Model, Rates, cells_of, rows_of
from parsph.physics.wall_function import (
    C_LOG,
    KAPPA,
    WALL_LAW_TANGENTIAL,
    Y_PLUS_SUBLAYER,
    friction_velocity,
    psi_depth,
)

NU = 1e-6


def test_friction_velocity_solves_the_log_law():
    for speed, y in [(3.0, 0.02), (0.5, 0.005), (0.05, 0.01)]:
        ut = friction_velocity(speed, y, NU)
        y_plus = y * ut / NU
        residual = speed / ut - (math.log(y_plus) / KAPPA + C_LOG)
        print(f"U = {speed} m/s, y = {y} m: u_tau = {ut:.5f} m/s, y+ = {y_plus:.0f}, "
              f"log-law residual {residual:.1e}")
        assert y_plus > Y_PLUS_SUBLAYER
        assert abs(residual) < 1e-9


def test_friction_velocity_in_the_sublayer():
    speed, y = 1e-4, 1e-3
    ut = friction_velocity(speed, y, NU)
    assert y * ut / NU < Y_PLUS_SUBLAYER
    assert abs(ut - math.sqrt(NU * speed / y)) < 1e-15
    assert friction_velocity(0.0, y, NU) == 0.0


def stream_over_wall(dx, speed, layers=8, profile=None, wall_sample=0.0, slab_axis=0):
    """A uniform stream u = (speed, 0, 0) (or u = (profile(z), 0, 0)) over a floor of three
    wall layers, periodic in x and y; p = 0 and g = 0, so the wall stress is the only force.
    wall_sample: the height of the seed's point M over each particle, in h (0: its own
    velocity). Returns the rows, their accelerations by the walls and the box."""
    side = SIDE * dx
    rows, cells, grid = water_over_bed(
        dx, layers, (lambda z: np.full_like(z, speed)) if profile is None else profile)
    h = 1.3 * dx
    kern = NAMES["wendland"]
    acc = np.zeros((len(rows), 3))
    drho = np.zeros(len(rows))
    shift = np.zeros((len(rows), 3))
    model = Model(dim=3, h=h, kern=kern, sig=sigma(kern, 3, h), nu0=NU, rho0=1000.0, c0=20.0,
                  b=1000.0 * 20.0 ** 2 / 7, gamma=7.0, pb=0.0, gx=0.0, gy=0.0, gz=0.0, fx=0.0, fy=0.0,
                  fz=0.0, ddt=DDT_NONE,
                  delta=0.0, adami=True, wall_law=WALL_LAW_TANGENTIAL, dx=dx, p_floor=0.0,
                  wall_sample=wall_sample * h, slab_axis=slab_axis,
                  psi_depth=psi_depth(kern, h / dx, 3), shift_a=0.0,
                  shift_u=0.0, renorm=False, cs=0.0, strain_in_pass=False,
                  mixing_depth=0.0, still_depth=0.0)
    wall = np.zeros((len(rows), 3))
    rates = Rates(acc, drho, shift, rows.nu_t, wall, np.zeros(len(rows), np.uint8))
    force_evaluation(rows_of(rows), cells_of(cells, grid), model, rates)
    # p = 0, g = 0 and a uniform stream: the walls' shear is the only force, and the force
    # pass reports it as the walls' force (the statistics' wall stress)
    fluid = rows.owned & (rows.kind == FLUID)
    if profile is None:
        assert np.array_equal(wall[fluid], acc[fluid])
    return rows, wall, side, h, kern


def test_stream_feels_the_log_law_stress():
    dx, speed = 0.02, 2.0
    rows, acc, side, h, kern = stream_over_wall(dx, speed)
    fluid = rows.owned & (rows.kind == FLUID)
    force = (rows.mass[fluid, None] * acc[fluid]).sum(axis=0) / side ** 2
    # the weights: |grad psi| of each fluid layer, from its wall neighbours
    sig = sigma(kern, 3, h)
    walls = np.flatnonzero(rows.kind == WALL)
    expected = 0.0
    depth = 0.0
    lattice = psi_depth(kern, h / dx, 3)
    for z in np.unique(np.round(rows.x[fluid, 2], 12)):
        a = np.flatnonzero(fluid & (np.abs(rows.x[:, 2] - z) < 1e-9))[0]
        r = rows.x[a] - rows.x[walls]
        dist = np.linalg.norm(r, axis=1)
        near = dist < 2 * h
        g = sum(rows.mass[w] / rows.rho[w] * dw(d, h, kern, sig) / d * rv
                for w, d, rv in zip(walls[near], dist[near], r[near]))
        y = max(dist[near].min() - 0.5 * dx, 0.25 * dx) if near.any() else None
        if y is not None:
            depth += abs(g[2]) * dx
            expected += 1000.0 * friction_velocity(speed, y, NU) ** 2 * abs(g[2]) * dx / lattice
    tau = 1000.0 * friction_velocity(speed, 0.5 * dx, NU) ** 2
    print(f"sum of |grad psi| dx over the layers {depth:.6f} (psi_depth {lattice:.6f}); wall "
          f"stress {-force[0]:.3f} Pa, rho u_tau^2 at y = dx/2: {tau:.3f} Pa; normal {force[2]:.1e}")
    # the share of the stress that the case's lattice gives each layer sums to one
    assert abs(depth / lattice - 1) < 1e-9
    assert abs(-force[0] / expected - 1) < 1e-9
    assert 0.85 < -force[0] / tau < 1.0
    assert abs(force[1]) < 1e-9 * abs(force[0]) and abs(force[2]) < 1e-9 * abs(force[0])


def test_psi_depth_is_the_continuum_half_on_wide_kernels():
    """The lattice's sum of |grad psi| dx next to a wall: 0.489 at h = 1.3 dx (Wendland),
    towards the continuum's 1/2 as the kernel covers more layers."""
    kern = NAMES["wendland"]
    narrow, wide = psi_depth(kern, 1.3, 3), psi_depth(kern, 2.0, 3)
    print(f"psi_depth: {narrow:.5f} at h = 1.3 dx, {wide:.5f} at 2 dx (3-D); "
          f"{psi_depth(kern, 1.3, 2):.5f} at 1.3 dx in 2-D")
    assert 0.48 < narrow < 0.495 and abs(wide - 0.5) < 1e-3


def log_profile(u_tau):
    return lambda z: u_tau * (np.log(z * u_tau / NU) / KAPPA + C_LOG)


def test_sampled_velocity_gives_the_log_law_stress():
    """The seed's friction-velocity estimate: over the log-law profile of u_tau the velocity
    sampled h above each near-wall particle gives the stress rho u_tau^2 of the profile; the
    particles' own velocities give it too (each sits on the profile)."""
    dx, u_tau = 0.02, 0.08
    tau = 1000.0 * u_tau ** 2
    out = {}
    for sample in (0.0, 1.0):
        rows, acc, side, h, kern = stream_over_wall(dx, 0.0, layers=10,
                                                    profile=log_profile(u_tau),
                                                    wall_sample=sample)
        fluid = rows.owned & (rows.kind == FLUID)
        force = (rows.mass[fluid, None] * acc[fluid]).sum(axis=0) / side ** 2
        out[sample] = -force[0] / tau
        print(f"wall_sample {sample} h: wall stress / rho u_tau^2 = {out[sample]:.4f}; "
              f"normal {force[2]:.1e} Pa")
        assert abs(force[1]) < 1e-9 * abs(force[0]) and abs(force[2]) < 1e-9 * abs(force[0])
    # the layers' shares sum to one (the test above), each particle sits on the profile,
    # and the Shepard mean at M of the log law is the law at the neighbours' geometric-mean
    # height: both give the profile's stress to the kernel sums' last bits (1.0000 here;
    # 0.979 and 0.963 with the continuum's 1/2 and the law read at M's own height)
    assert abs(out[0.0] - 1) < 1e-3
    assert abs(out[1.0] - 1) < 1e-3


def test_sampled_velocity_along_the_slab_axis_falls_back_to_the_own_velocity():
    """M along the slab axis would need neighbours beyond the one-cell halo: there the
    particle's own velocity is used, to the bit."""
    dx, u_tau = 0.02, 0.08
    own = stream_over_wall(dx, 0.0, profile=log_profile(u_tau))[1]
    fallback = stream_over_wall(dx, 0.0, profile=log_profile(u_tau), wall_sample=1.0,
                                slab_axis=2)[1]
    sampled = stream_over_wall(dx, 0.0, profile=log_profile(u_tau), wall_sample=1.0)[1]
    assert np.array_equal(own, fallback)
    assert not np.array_equal(own, sampled)
