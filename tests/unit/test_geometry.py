"""Geometry at every spacing: water, tank and solid faces where the case puts them, and the
water's volume and mass exact, whether or not dx divides the lengths (a lattice whose count
is floored shrinks the box: the SPHERIC box was 2.35 cm short at dx = 0.0275)."""

import numpy as np
import pytest

from parsph.case import load
from parsph.config import resolve
from parsph.particles import FLUID, WALL

DAM = load("dam_break")
BOX_LO = np.array([0.6635, 0.2985, 0.0])
BOX_HI = np.array([0.8245, 0.7015, 0.161])


def initial(name, **params):
    cls = load(name)
    case = cls(resolve(cls.Params, {k: repr(v) for k, v in params.items()}))
    return case, case.particles()


def spacing(coords):
    """Lattice spacing along one axis from the distinct coordinates of a block."""
    return float(np.diff(np.unique(np.round(coords, 12))).mean())


def faces(x, dim):
    """(lo, hi, spacing) per axis of a cell-centred block: its outer particles +- half a
    spacing."""
    out = []
    for ax in range(dim):
        s = spacing(x[:, ax])
        out.append((x[:, ax].min() - s / 2, x[:, ax].max() + s / 2, s))
    return out


@pytest.mark.parametrize("dx", [0.04, 0.0275, 0.55 / 30, 0.02, 0.0125])
def test_dam_break_geometry_is_exact(dx):
    case, init = initial("dam_break", dx=dx)
    fluid = init.kind == FLUID
    x = init.x
    col = faces(x[fluid], 3)
    worst = 0.0
    for (lo, hi, s), (want_lo, want_hi) in zip(col, [(1.992, 3.22), (0.0, 1.0), (0.0, 0.55)]):
        worst = max(worst, abs(lo - want_lo), abs(hi - want_hi))
        assert abs(s / dx - 1) <= 0.05
    volume = 1.228 * 1.0 * 0.55
    mass = float(init.mass[fluid].sum())
    assert worst <= 1e-9
    assert abs(mass / (1000.0 * volume) - 1) <= 1e-12
    # the box: a solid block whose surface is half a spacing in front of its outer layer
    box = (init.kind == WALL) & np.all((x > BOX_LO - 1e-9) & (x < BOX_HI + 1e-9), axis=1)
    box &= x[:, 2] > 0
    blo_hi = faces(x[box], 3)
    box_err = max(max(abs(lo - a), abs(hi - b)) for (lo, hi, _), a, b in zip(blo_hi, BOX_LO, BOX_HI))
    rule_err = max(max(abs(x[box, ax].min() - dx / 2 - BOX_LO[ax]),
                       abs(x[box, ax].max() + dx / 2 - BOX_HI[ax])) for ax in range(3))
    assert box_err <= 1e-9
    assert rule_err <= 0.05 * dx  # with dx itself as the half spacing: the stretch is small
    # tank walls: the first layer half a spacing outside each face
    wall = (init.kind == WALL) & ~box
    tank = [x[wall & (x[:, 0] < 0), 0].max() + dx / 2, x[wall & (x[:, 0] > 3.22), 0].min() - dx / 2,
            x[wall & (x[:, 1] < 0), 1].max() + dx / 2, x[wall & (x[:, 1] > 1.0), 1].min() - dx / 2,
            x[wall & (x[:, 2] < 0), 2].max() + dx / 2]
    assert np.allclose(tank, [0.0, 3.22, 0.0, 1.0, 0.0], atol=1e-9)
    # sensors on the true faces, inside the box's breadth
    sensors = {p.name: p.point for p in case.probes() if hasattr(p, "point")}
    for name, (px, py, pz) in sensors.items():
        on_face = px == BOX_HI[0] if name in ("P1", "P2", "P3", "P4") else pz == BOX_HI[2]
        assert on_face and BOX_LO[1] < py < BOX_HI[1], name
    print(f"dx = {dx:.5f}: {fluid.sum()} fluid, {box.sum()} box particles; water faces within "
          f"{worst:.1e} m, volume and mass exact to {abs(mass / (1000 * volume) - 1):.1e}; box "
          f"faces within {box_err:.1e} m ({rule_err / dx:.3f} dx by the half-spacing rule)")


# (case, parameters, fluid box lo, hi) at spacings that do not divide the lengths
AUDIT = [
    ("hydrostatic", {"dim": 2, "dx": 0.03}, (0, 0), (1.0, 1.0)),
    ("hydrostatic", {"dim": 3, "dx": 0.07, "breadth": 0.5}, (0, 0, 0), (1.0, 0.5, 1.0)),
    ("dam_break_2d", {"dx": 0.03, "a": 1.0, "height": 2.0}, (0, 0), (1.0, 2.0)),
    ("taylor_green", {"dx": 0.03}, (0, 0), (1.0, 1.0)),
    ("poiseuille", {"dx": 7e-5}, (0, 0), (None, 1e-3)),
    ("channel", {"dx": 0.0093, "lx": 2.3, "ly": 1.1}, (0, 0, 0), (0.23, 0.11, 0.1)),
]


@pytest.mark.parametrize("name,params,lo,hi", AUDIT)
def test_every_case_fills_its_water_exactly(name, params, lo, hi):
    case, init = initial(name, **params)
    dim = len(lo)
    fluid = init.kind == FLUID
    got = faces(init.x[fluid], dim)
    nominal = 1.0
    for ax, ((a, b, s), want_lo, want_hi) in enumerate(zip(got, lo, hi)):
        if want_hi is None:  # a periodic length the case chooses
            want_hi = b
        assert abs(a - want_lo) <= 1e-9 * max(1.0, want_hi) and abs(b - want_hi) <= 1e-9 * want_hi
        assert abs(s / params["dx"] - 1) <= 0.05
        nominal *= want_hi - want_lo
    rho = case.physics().rho0
    err = abs(float(init.mass[fluid].sum()) / (rho * nominal) - 1)
    print(f"{name} {params}: {fluid.sum()} fluid particles fill the box exactly; mass error {err:.1e}")
    assert err <= 1e-12


@pytest.mark.parametrize("dx", [0.04, 0.0275, 0.55 / 30])
def test_walls_carry_their_wetted_area(dx):
    """The wall function's areas (parsph.geometry.areas): the dam break's tank (floor and
    the four walls to their height) and the box's five wetted faces, the 2-D tank's floor
    and sides, the channel's bed, each summed exactly; only the first row under a face
    carries any, one cell's face each (two on the box's edges, three on its top corners)."""
    case, init = initial("dam_break", dx=dx)
    height = case.p.wall_height
    box = BOX_HI - BOX_LO
    want = (3.22 * 1.0 + 2 * (3.22 + 1.0) * height
            + 2 * (box[0] + box[1]) * box[2] + box[0] * box[1])
    got = float(init.area.sum())
    assert np.all(init.area[init.kind == FLUID] == 0.0)
    carrying = init.area > 0
    cells = np.unique(np.round(init.area[carrying] / dx ** 2, 1))
    print(f"dam break dx = {dx:.5f}: wetted area {got:.9f} m^2 (exact {want:.9f}), "
          f"{carrying.sum()} wall particles carry it, in units of dx^2: {cells}")
    assert abs(got / want - 1) < 1e-12
    assert set(np.round(cells).astype(int)) <= {1, 2, 3}
    # the tank's concave corners carry none: the floor's row under x < 0 or x > 3.22
    corner = (init.x[:, 2] < 0) & ((init.x[:, 0] < 0) | (init.x[:, 0] > 3.22))
    assert np.all(init.area[corner] == 0.0)
    for name, params, want in [
            ("dam_break_2d", {"dx": dx, "a": 1.0, "height": 2.0}, 5.0 + 2 * 1.2 * 2.0),
            ("channel", {"dx": 0.1 / 11, "lx": 2.3, "ly": 1.1}, 0.23 * 0.11)]:
        _, other = initial(name, **params)
        got = float(other.area.sum())
        print(f"{name}: wetted area {got:.9f} (exact {want:.9f})")
        assert abs(got / want - 1) < 1e-12
