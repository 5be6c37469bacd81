"""3-D dam break against a box: SPHERIC Test 2 (MARIN experiment, Kleefsman et al. 2005).

Physics: a water column 1.228 x 1.0 x 0.55 m stands against the wall x = 3.22 m of a tank
3.22 x 1.0 x 1.0 m (open top; its walls are `wall_height` high, and fluid thrown over them
leaves the domain through the outflow, counted in the log);
released at t = 0, it runs along the dry floor, hits a box 0.161 x 0.403 x 0.161 m (faces
at x = 0.6635 and 0.8245, centred in y) and the far wall. Walls and box are boundary
particles, the walls two layers deep (all that a fluid particle 0.1 dx or more off a wall
reaches: `layers`), the box solid; by default the generalised
wall boundary (Adami et al. 2012) with the log-law wall function for the wall shear (the
seed's; parsph/physics/wall_function.py) and the Smagorinsky model.
Probes: water heights H1..H4 at x = 0.496 (behind the box), 0.992, 1.488 (nearest the door),
2.638 (in the reservoir), at y = 0.5; pressures P1..P4 on the box face towards the water
(z = 0.021 ... 0.141), P5..P8 on its top, 0.176 m from the box side y = 0.2985 (the drawing's
lateral position); P1 and P3 also averaged over the face patch each sensor stands for
(P1_area, P3_area). The gauge names are those of DESIGN.md section 4 and the codes that
compare with these data (AQUAgpusph, Lethe); the data file's header has H1 and H3 swapped.
Reference: K.M.T. Kleefsman et al., J. Comput. Phys. 206 (2005) 363-393; the measured
series is in ../shared/data/spheric_test2/ (its README explains the H columns). The seed's
authors' SPH set-up used dx = 0.55/30 m (108,540 fluid particles).
Run: mpirun -n 2 python -m parsph dam_break
Geometry: water, tank and box are where the experiment has them at every spacing: the water
and the box are lattices stretched to fit their boxes exactly (spacing within dx / (2n) of
dx, n the count along an axis), the tank walls start half a spacing outside its faces.
Defaults settled on runs at dx = 0.04 to 2 s (docs/validation/dam_break.md): the wall
pressure floored at 0 (walls never pull), the experiment's 1 m walls with an outflow, the
strain rate from the previous force pass (one neighbour sweep per step), CFL 0.2; the wall
function's stress on the wetted area that each wall particle carries (the first row under
the tank's faces and the box's five wetted ones), a wall under less than half a layer of
water giving its area in proportion (`wall_wet_layer` 0.5: the dry floor ahead of the front
does not pull on it; docs/validation/dam_break.md, "The wall function's area").
Cost: dx = 0.04 m (default): 10,850 fluid + 15,932 wall particles, about 8,400 steps to
t = 2 s, 10 minutes on 2 cores; dx = 0.0275 (0.55/20): 32,400 fluid + 32,828 wall
particles, about 12,400 steps; dx = 0.55/30 (the seed's): 110,550 fluid + 74,722 wall
particles, about 18,500 steps (docs/validation/dam_break.md gives the wall times).
"""

import math
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import param
from parsph.geometry import areas, combine, hydrostatic_density, lattice, volumes, wall_layers
from parsph.particles import WALL
from parsph.physics.model import Physics
from parsph.probes import AreaProbe, HeightGauge, PointProbe

TANK = (3.22, 1.0, 1.0)
COLUMN_X0 = 3.22 - 1.228
COLUMN_HEIGHT = 0.55
BOX_LO = (0.6635, 0.5 - 0.403 / 2, 0.0)
BOX_HI = (0.8245, 0.5 + 0.403 / 2, 0.161)
GAUGES = {"H1": 0.496, "H2": 0.992, "H3": 1.488, "H4": 2.638}
SENSORS = {"P1": (0.8245, 0.021), "P2": (0.8245, 0.061), "P3": (0.8245, 0.101),
           "P4": (0.8245, 0.141), "P5": (0.8035, 0.161), "P6": (0.7635, 0.161),
           "P7": (0.7235, 0.161), "P8": (0.6835, 0.161)}
SENSOR_Y = BOX_LO[1] + 0.176
# P1..P4 stand 0.04 m apart up the face: each stands for a 0.04 x 0.04 m patch of it
PATCH = 0.04
G = 9.81


@dataclass
class Params:
    dx: float = param(0.04, "m", lo=0.005, hi=0.1, help="particle spacing")
    wall: str = param("adami", choices=("dynamic", "adami"),
                      help="boundary treatment (dynamic boundary particles hold the fluid"
                           " about one spacing off the floor)")
    les: bool = param(True, help="Smagorinsky model on/off")
    wall_law: bool = param(True, help="log-law wall function for the wall shear (else no-slip)")
    wall_normal_viscosity: bool = param(True, help="with wall_law: keep the wall-normal part of"
                                                    " the fluid-wall viscous force")
    wall_wet_layer: float = param(0.5, lo=0.0, hi=1.0,
                                  help="with wall_law: a wall is wet (all its area sheds the"
                                       " stress) under this fraction of a layer of water, in"
                                       " part below it (the dry floor ahead of a front)")
    wall_pressure_floor: bool = param(True, help="adami: floor the wall pressure at 0 (walls"
                                                 " never pull the fluid)")
    cfl: float = param(0.2, lo=0.0, hi=1.0, lo_open=True, help="time-step safety factor")
    cs: float = param(0.12, lo=0.0, hi=1.0, help="Smagorinsky constant")
    strain_rate: str = param("previous", choices=("current", "previous"),
                             help="LES strain rate of this step (own sweep) or of the previous"
                                  " force pass (one sweep per step)")
    strain_every: int = param(4, lo=1, hi=64, help="with strain_rate previous: nu_T renewed"
                                                   " every this many steps")
    delta: float = param(0.1, lo=0.0, hi=1.0, help="density diffusion coefficient")
    c0: float = param(40.0, "m/s", lo=1.0, help="speed of sound (>= 10 sqrt(2 g 0.55))")
    wall_height: float = param(1.0, "m", lo=1.0, hi=2.0,
                               help="height of the tank walls (the experiment's are 1 m; water"
                                    " thrown over them leaves through the outflow)")
    t_end: float = param(2.0, "s", lo=0.0, help="end time")


class DamBreak(Case):
    Params = Params
    output_every = 0.05
    probe_every = 0.002

    def layers(self):
        """Wall layers, at 0.5 and 1.5 dx beyond the walls' faces: with h = 1.3 dx a third at
        2.5 dx is within the support (2h = 2.6 dx) only of fluid less than 0.1 dx from the
        face, which then misses the kernel's tail beyond q = 1.92 (docs/validation/
        dam_break.md, "Wall depth")."""
        return 2

    def physics(self):
        p = self.p
        return Physics(dim=3, dx=p.dx, h_over_dx=1.3, c0=p.c0, nu=1e-6, gz=-G, wall=p.wall,
                       les=p.les, cs=p.cs, delta=p.delta, ddt="fourtakas",
                       wall_law=p.wall_law, wall_normal_viscosity=p.wall_normal_viscosity,
                       wall_wet_layer=p.wall_wet_layer,
                       wall_pressure_floor=p.wall_pressure_floor, cfl=p.cfl,
                       strain_rate=p.strain_rate, strain_every=p.strain_every)

    def domain(self):
        # the margin of three layers, which the walls had: the cells stay where they were
        m = (math.ceil(2 * 1.3) + 1) * self.p.dx
        return Domain((-m, -m, -m), (TANK[0] + m, TANK[1] + m, 2.5), outflow=True)

    def solid_depth(self, x):
        """Depth of x beyond the tank's faces (the floor, and the side walls below their top)
        or inside the box from its sides and top (the box stands on the floor), m."""
        x = np.asarray(x, dtype=np.float64)
        beyond = np.max(np.stack([-x[:, 0], x[:, 0] - TANK[0], -x[:, 1], x[:, 1] - TANK[1]]),
                        axis=0)
        tank = np.maximum(np.where(x[:, 2] < self.p.wall_height, beyond, 0.0), -x[:, 2])
        box = np.min(np.stack([x[:, 0] - BOX_LO[0], BOX_HI[0] - x[:, 0], x[:, 1] - BOX_LO[1],
                               BOX_HI[1] - x[:, 1], BOX_HI[2] - x[:, 2]]), axis=0)
        return np.maximum(tank, np.where(x[:, 2] >= 0.0, box, 0.0))

    def particles(self, region=None):
        p = self.p
        fluid = lattice((COLUMN_X0, 0.0, 0.0), (TANK[0], TANK[1], COLUMN_HEIGHT), p.dx, 3, region)
        tank = wall_layers((0.0, 0.0, 0.0), (TANK[0], TANK[1], p.wall_height), p.dx, self.layers(), 3,
                           [(True, True), (True, True), (True, False)], region)
        # the box stands on the floor: its faces but the bottom are wetted
        box = lattice(BOX_LO, BOX_HI, p.dx, 3, region, kind=WALL,
                      wetted=[(True, True), (True, True), (False, True)])
        x, ids, kind = combine(fluid, tank, box)
        depth = np.where(x[:, 0] >= COLUMN_X0, np.maximum(COLUMN_HEIGHT - x[:, 2], 0.0), 0.0)
        rho = hydrostatic_density(depth, 1000.0, p.c0, 7.0, G)
        mass = 1000.0 * volumes(3, fluid, tank, box)
        return Initial(id=ids, x=x, v=np.zeros_like(x), rho=rho, mass=mass, kind=kind,
                       area=areas(fluid, tank, box))

    def probes(self):
        step = 0.25 * self.p.dx
        gauges = [HeightGauge(name, x, 0.5, 0.0, 1.0, step) for name, x in GAUGES.items()]
        sensors = [PointProbe(name, (x, SENSOR_Y, z)) for name, (x, z) in SENSORS.items()]
        patches = [AreaProbe(f"{name}_area", (SENSORS[name][0], SENSOR_Y, SENSORS[name][1]),
                             (0.0, PATCH, PATCH), 5) for name in ("P1", "P3")]
        return gauges + sensors + patches
