"""Log-law wall function (parsph/physics/wall_function.py): the friction velocity solves the
log law (and the sublayer law), and in the force pass a stream over a wall feels the stress
rho u_tau^2 per unit of the wetted area, against the stream, with nothing along the normal,
on the lattice and on disordered water alike."""

import math

import numpy as np
from bed import SIDE, share_walls, water_over_bed

from parsph.kernels import NAMES, sigma, w
from parsph.particles import FLUID, WALL
from parsph.physics.continuity import DDT_NONE
from parsph.physics.forces import force_evaluation
from parsph.physics.records import Model, Rates, cells_of, rows_of
from parsph.physics.walls import one_layer_sum
from parsph.physics.wall_function import (
    C_LOG,
    KAPPA,
    WALL_LAW_TANGENTIAL,
    Y_PLUS_SUBLAYER,
    friction_velocity,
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


def stream_over_wall(dx, speed, layers=8, profile=None, wall_sample=0.0, slab_axis=0,
                     jitter=0.0, wet=None, wet_layer=0.0):
    """A uniform stream u = (speed, 0, 0) (or u = (profile(z), 0, 0)) over a floor of three
    wall layers, periodic in x and y; p = 0 and g = 0, so the wall stress is the only force.
    wall_sample: the height of the seed's point M over each particle, in h (0: its own
    velocity); jitter: the fluid particles moved by up to this many dx along each axis;
    wet(x): where there is water; wet_layer: Physics.wall_wet_layer. Returns the rows, their
    accelerations by the walls, the box's side and h."""
    side = SIDE * dx
    rows, cells, grid = water_over_bed(
        dx, layers, (lambda z: np.full_like(z, speed)) if profile is None else profile,
        jitter=jitter, wet=wet)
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
                  wet_sum=wet_layer * 1000.0 * one_layer_sum(kern, h / dx, 3), shift_a=0.0,
                  shift_u=0.0, renorm=False, cs=0.0, strain_in_pass=False,
                  mixing_depth=0.0, still_depth=0.0)
    share_walls(rows, cells, grid, model)
    wall = np.zeros((len(rows), 3))
    rates = Rates(acc, drho, shift, rows.nu_t, wall, np.zeros(len(rows), np.uint8))
    force_evaluation(rows_of(rows), cells_of(cells, grid), model, rates)
    # p = 0, g = 0 and a uniform stream: the walls' shear is the only force, and the force
    # pass reports it as the walls' force (the statistics' wall stress)
    fluid = rows.owned & (rows.kind == FLUID)
    if profile is None:
        assert np.array_equal(wall[fluid], acc[fluid])
    return rows, wall, side, h


def area_shares(rows, dx, h):
    """Each owned fluid row's share of the wetted area over its mass, s_a = sum_w rho0 A_w
    W_aw / sum_f m_f W_wf (1/m), and its distance y to the bed as the force pass takes it,
    computed here from the particles directly (the walls' images included)."""
    kern = NAMES["wendland"]
    sig = sigma(kern, 3, h)
    fluid = np.flatnonzero(rows.kind == FLUID)
    walls = np.flatnonzero(rows.kind == WALL)
    kernel = np.vectorize(lambda r: w(r, h, kern, sig) if r < 2 * h else 0.0)
    weights = kernel(np.linalg.norm(rows.x[walls][:, None] - rows.x[fluid][None], axis=2))
    # an owned wall's share, from all its neighbours; its periodic images carry the same
    own = rows.owned[walls]
    by_id = np.zeros(int(rows.id.max()) + 1)
    by_id[rows.id[walls][own]] = (1000.0 * rows.area[walls][own]
                                  / np.maximum(weights[own] @ rows.mass[fluid], 1e-300))
    share = by_id[rows.id[walls]]
    owned = rows.owned[fluid]
    s = (share[:, None] * weights).sum(axis=0)[owned]
    dist = np.linalg.norm(rows.x[walls][:, None] - rows.x[fluid][None], axis=2)
    y = np.maximum(dist.min(axis=0) - 0.5 * dx, 0.25 * dx)[owned]
    return fluid[owned], s, y


def test_stream_feels_the_log_law_stress():
    """Each fluid particle takes rho0 u_tau^2 over its share of the wetted area, and the
    shares sum to the bed's area: exactly on the lattice, and on water whose particles are
    moved by up to 0.3 dx (where the solid fraction's gradient weights, which assume the
    lattice, gave the channel's disordered near-bed water 0.75-0.78 of the stress)."""
    dx, speed = 0.02, 2.0
    tau = 1000.0 * friction_velocity(speed, 0.5 * dx, NU) ** 2
    for jitter in (0.0, 0.3):
        rows, acc, side, h = stream_over_wall(dx, speed, jitter=jitter)
        fluid = rows.owned & (rows.kind == FLUID)
        force = (rows.mass[fluid, None] * acc[fluid]).sum(axis=0) / side ** 2
        rows_f, s, y = area_shares(rows, dx, h)
        area = (rows.mass[rows_f] * s).sum() / 1000.0 / side ** 2
        near = s > 0
        expected = sum(rows.mass[a] * s_a * friction_velocity(speed, y_a, NU) ** 2
                       for a, s_a, y_a in zip(rows_f[near], s[near], y[near])) / side ** 2
        print(f"jitter {jitter} dx: shared area / bed area {area:.12f}; wall stress "
              f"{-force[0]:.4f} Pa (the shares' sum {expected:.4f}), rho u_tau^2 at y = dx/2: "
              f"{tau:.4f} Pa; normal {force[2]:.1e}")
        assert abs(area - 1) < 1e-12
        # on the lattice exactly; on the moved particles the wall normal (-grad psi) tilts
        # a little, so the tangential speed and direction differ from the stream's (1.4e-5)
        assert abs(-force[0] / expected - 1) < (1e-9 if jitter == 0.0 else 1e-4)
        if jitter == 0.0:
            # the second layer's share is read at 1.5 dx, where u_tau of the stream is lower
            assert 0.85 < -force[0] / tau < 1.0
            assert abs(force[1]) < 1e-9 * abs(force[0]) and abs(force[2]) < 1e-9 * abs(force[0])
        else:
            # particles moved nearer to the bed read a larger u_tau of the same stream
            assert 0.9 < -force[0] / tau < 1.1
            assert abs(force[1]) < 1e-2 * abs(force[0]) and abs(force[2]) < 1e-2 * abs(force[0])


def shed_area(rows, h):
    """The wall area (m^2) that the walls' shares (rows.share, from the wall pass) give the
    owned fluid rows: sum_a m_a sum_w share_w W_aw / rho0."""
    kern = NAMES["wendland"]
    sig = sigma(kern, 3, h)
    fluid = np.flatnonzero(rows.owned & (rows.kind == FLUID))
    walls = np.flatnonzero((rows.kind == WALL) & (rows.share > 0))
    kernel = np.vectorize(lambda r: w(r, h, kern, sig) if r < 2 * h else 0.0)
    weights = kernel(np.linalg.norm(rows.x[walls][:, None] - rows.x[fluid][None], axis=2))
    return float(rows.mass[fluid] @ (rows.share[walls] @ weights)) / 1000.0


def test_dry_wall_beyond_a_sheet_edge_sheds_in_proportion():
    """Water over half of the bed (a sheet of 8 layers, two edges across the stream): with
    wall_wet_layer 0 every wall with fluid neighbours gives all its area, the dry bed
    within the kernel's reach of the edges too; with 0.5 (the dam breaks') a wall under
    less than half a layer of water gives its area in proportion, so the area the water
    takes is the wetted area's to a fraction of a spacing along each edge."""
    dx, speed = 0.02, 2.0
    half = 0.5 * SIDE * dx
    wetted = half * SIDE * dx
    edges = 2 * SIDE * dx  # the sheet's two edges (the bed is periodic along x)
    over = {}
    for wet_layer in (0.0, 0.5, 1.0):
        rows, _, _, h = stream_over_wall(dx, speed, wet=lambda x: x[:, 0] < half,
                                         wet_layer=wet_layer)
        over[wet_layer] = (shed_area(rows, h) - wetted) / (edges * dx)
        print(f"wall_wet_layer {wet_layer}: the water takes the wetted area plus "
              f"{over[wet_layer]:+.3f} dx along each edge")
    assert over[0.0] > 1.0
    assert abs(over[0.5]) < 0.5
    assert over[1.0] < over[0.5]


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
        rows, acc, side, h = stream_over_wall(dx, 0.0, layers=10, profile=log_profile(u_tau),
                                              wall_sample=sample)
        fluid = rows.owned & (rows.kind == FLUID)
        force = (rows.mass[fluid, None] * acc[fluid]).sum(axis=0) / side ** 2
        out[sample] = -force[0] / tau
        print(f"wall_sample {sample} h: wall stress / rho u_tau^2 = {out[sample]:.4f}; "
              f"normal {force[2]:.1e} Pa")
        assert abs(force[1]) < 1e-9 * abs(force[0]) and abs(force[2]) < 1e-9 * abs(force[0])
    # the shares sum to the bed's area (the test above), each particle sits on the profile,
    # and the Shepard mean at M of the log law is the law at the neighbours' geometric-mean
    # height: both give the profile's stress to the kernel sums' last bits (1.0000 here;
    # 0.963 with the law read at M's own height)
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
