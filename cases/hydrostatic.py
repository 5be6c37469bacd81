"""Hydrostatic tank: still water settling under gravity; exact answer p = rho g (depth - z).

Physics: a water column `depth` deep in a tank `width` wide (2-D; in 3-D also `breadth`
deep along y, periodic), walls of boundary particles on the sides and the floor, open top.
Started from the hydrostatic density, it must stay at rest with p = rho0 g (depth - z).
Reference: the exact hydrostatic pressure; the standard SPH wall test (e.g. Adami et al.
2012, JCP 231, sec. 4.1).
Run: python -m parsph hydrostatic --set dim=2
Cost: 2-D at dx = 0.05 m, t_end = 2 s: about 700 particles, 3000 steps, ~10 s on one core.
"""

import math
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import param
from parsph.geometry import areas, combine, hydrostatic_density, lattice, volumes, wall_layers
from parsph.physics.model import Physics
from parsph.probes import HeightGauge, PointProbe


@dataclass
class Params:
    dim: int = param(2, choices=(2, 3), help="spatial dimensions")
    depth: float = param(1.0, "m", lo=0.0, lo_open=True, help="water depth")
    width: float = param(1.0, "m", lo=0.0, lo_open=True, help="tank width along x")
    breadth: float = param(0.5, "m", lo=0.0, lo_open=True, help="periodic extent along y (3-D)")
    dx: float = param(0.05, "m", lo=0.0, lo_open=True, help="particle spacing")
    g: float = param(9.81, "m/s^2", lo=0.0, help="gravity")
    c0: float = param(30.0, "m/s", lo=0.0, lo_open=True, help="speed of sound (>= 10 sqrt(g depth))")
    nu: float = param(1e-6, "m^2/s", lo=0.0, help="kinematic viscosity")
    wall: str = param("adami", choices=("dynamic", "adami"), help="boundary treatment")
    delta: float = param(0.1, lo=0.0, hi=1.0, help="density diffusion coefficient")
    t_end: float = param(2.0, "s", lo=0.0, help="end time")


class Hydrostatic(Case):
    Params = Params
    output_every = 0.5
    probe_every = 0.01

    def up(self):
        return self.p.dim - 1  # vertical axis: y in 2-D, z in 3-D

    def layers(self):
        return math.ceil(2 * 1.3)

    def physics(self):
        p = self.p
        g = [0.0, 0.0, 0.0]
        g[self.up()] = -p.g
        return Physics(dim=p.dim, dx=p.dx, h_over_dx=1.3, c0=p.c0, nu=p.nu, gx=g[0], gy=g[1],
                       gz=g[2], wall=p.wall, delta=p.delta, ddt="fourtakas")

    def _box(self):
        p = self.p
        if p.dim == 2:
            return (0.0, 0.0, 0.0), (p.width, p.depth, 0.0)
        return (0.0, 0.0, 0.0), (p.width, p.breadth, p.depth)

    def domain(self):
        p, up = self.p, self.up()
        lo, hi = map(list, self._box())
        margin = (self.layers() + 1) * p.dx
        lo[0] -= margin
        hi[0] += margin
        lo[up] -= margin
        hi[up] = p.depth * 1.5 + margin
        periodic = (False, p.dim == 3, False)
        return Domain(tuple(lo), tuple(hi), periodic)

    def particles(self, region=None):
        p, up = self.p, self.up()
        lo, hi = self._box()
        fluid = lattice(lo, hi, p.dx, p.dim, region)
        wall_top = list(hi)
        wall_top[up] = p.depth + 4 * p.dx  # side walls a little above the water
        closed = [(True, True), (False, False), (True, False)] if p.dim == 3 else \
            [(True, True), (True, False)]
        walls = wall_layers(lo, wall_top, p.dx, self.layers(), p.dim, closed, region)
        x, ids, kind = combine(fluid, walls)
        rho = hydrostatic_density(np.maximum(p.depth - x[:, up], 0.0), 1000.0, p.c0, 7.0, p.g)
        mass = 1000.0 * volumes(p.dim, fluid, walls)
        return Initial(id=ids, x=x, v=np.zeros_like(x), rho=rho, mass=mass, kind=kind,
                       area=areas(fluid, walls))

    def probes(self):
        p = self.p
        mid_y = 0.5 * p.breadth if p.dim == 3 else 0.0
        point = [0.5 * p.width, mid_y, 0.0]
        point[self.up()] = 0.1 * p.depth
        gauge = HeightGauge("height", 0.5 * p.width, mid_y, 0.0, 1.5 * p.depth, 0.25 * p.dx,
                            axis=self.up())
        return [PointProbe("p_bottom", tuple(point)), gauge]
