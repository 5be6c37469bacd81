"""2-D dam break on a dry bed: the surge front against Martin & Moyce (1952).

Physics: a water column `a` wide and `height` high at rest against the left wall of a tank
collapses under gravity; the front runs along the dry floor. In the units of Martin & Moyce,
T = t sqrt(2 g / a) and Z = front / a, probes.csv records T and Z (and the front in m).
Reference: J.C. Martin & W.J. Moyce (1952), Phil. Trans. R. Soc. A 244, 312-324, the
column with n^2 = height / a = 2; the points in MARTIN_MOYCE below are the ones commonly
reproduced from their figure in SPH and MPS validations (e.g. Koshizuka & Oka 1996), read to
about +-0.05 in Z. Experiments lag simple models early on (gate opening, surface tension).
Walls: the 3-D dam break's choices (generalised walls with the floor on their pressure and
the log-law wall function), which put the front at T = 2.65 9.6 % ahead of the measured at
dx = a/100 where dynamic boundary particles put it 10.5 % ahead
(docs/validation/dam_break_2d.md).
Run: mpirun -n 2 python -m parsph dam_break_2d
Cost: dx = a/25: 2,000 particles, ~2,500 steps to T = 2.5, ~10 s on one core.
"""

import math
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import param
from parsph.geometry import areas, combine, hydrostatic_density, lattice, volumes, wall_layers
from parsph.physics.model import Physics
from parsph.probes import Clock, Front

# (T, Z) for n^2 = 2
MARTIN_MOYCE = [(0.41, 1.11), (0.84, 1.22), (1.19, 1.44), (1.43, 1.67), (1.63, 1.89),
                (1.83, 2.11), (1.98, 2.33), (2.20, 2.56), (2.32, 2.78), (2.51, 3.00),
                (2.65, 3.22), (2.83, 3.44), (2.98, 3.67)]


@dataclass
class Params:
    a: float = param(1.0, "m", lo=0.0, lo_open=True, help="column width")
    height: float = param(2.0, "m", lo=0.0, lo_open=True, help="column height")
    length: float = param(5.0, "m", lo=0.0, lo_open=True, help="tank length (>= 4 a for the data)")
    dx: float = param(0.04, "m", lo=0.0, lo_open=True, help="particle spacing")
    c0: float = param(45.0, "m/s", lo=0.0, lo_open=True, help="speed of sound (~10 sqrt(g height))")
    wall: str = param("adami", choices=("dynamic", "adami"), help="boundary treatment")
    wall_law: bool = param(True, help="log-law wall function for the wall shear (else no-slip)")
    wall_normal_viscosity: bool = param(True, help="with wall_law: keep the wall-normal part of"
                                                   " the fluid-wall viscous force")
    wall_wet_layer: float = param(0.5, lo=0.0, hi=1.0,
                                  help="with wall_law: a wall is wet (all its area sheds the"
                                       " stress) under this fraction of a layer of water, in"
                                       " part below it (the dry floor ahead of a front)")
    wall_pressure_floor: bool = param(True, help="adami: floor the wall pressure at 0 (walls"
                                                 " never pull)")
    delta: float = param(0.1, lo=0.0, hi=1.0, help="density diffusion coefficient")
    les: bool = param(False, help="Smagorinsky model on/off")
    cs: float = param(0.12, lo=0.0, hi=1.0, help="Smagorinsky constant")
    t_end: float = param(0.6, "s", lo=0.0, help="end time (T = 2.66 for a = 1 m)")


G = 9.81


class DamBreak2D(Case):
    Params = Params
    measured = MARTIN_MOYCE  # for python -m parsph.post dam_break_2d
    output_every = 0.1
    probe_every = 0.005

    def physics(self):
        p = self.p
        return Physics(dim=2, dx=p.dx, h_over_dx=1.3, c0=p.c0, nu=1e-6, gy=-G, wall=p.wall,
                       delta=p.delta, ddt="fourtakas", les=p.les, cs=p.cs, wall_law=p.wall_law,
                       wall_normal_viscosity=p.wall_normal_viscosity,
                       wall_wet_layer=p.wall_wet_layer,
                       wall_pressure_floor=p.wall_pressure_floor)

    def layers(self):
        return math.ceil(2 * 1.3)

    def domain(self):
        p = self.p
        m = (self.layers() + 1) * p.dx
        return Domain((-m, -m, 0.0), (p.length + m, 2.0 * p.height + m, 0.0))

    def particles(self, region=None):
        p = self.p
        fluid = lattice((0.0, 0.0, 0.0), (p.a, p.height, 0.0), p.dx, 2, region)
        walls = wall_layers((0.0, 0.0, 0.0), (p.length, 1.2 * p.height, 0.0), p.dx,
                            self.layers(), 2, [(True, True), (True, False)], region)
        x, ids, kind = combine(fluid, walls)
        # hydrostatic density in the column, and in the walls beneath and beside it
        depth = np.where(x[:, 0] < p.a, np.maximum(p.height - x[:, 1], 0.0), 0.0)
        rho = hydrostatic_density(depth, 1000.0, p.c0, 7.0, G)
        mass = 1000.0 * volumes(2, fluid, walls)
        return Initial(id=ids, x=x, v=np.zeros_like(x), rho=rho, mass=mass, kind=kind,
                       area=areas(fluid, walls))

    def probes(self):
        p = self.p
        return [Clock("T", math.sqrt(2 * G / p.a)), Front("Z", axis=0, scale=p.a),
                Front("front", axis=0)]
