"""Plane Poiseuille flow between two fixed plates, driven by a body force (Morris et al. 1997).

Physics: plates at y = 0 and y = width, periodic along x (and z in 3-D), fluid at rest at
t = 0 pushed by a body force per unit mass `force` along x. The steady profile is exact:
u(y) = force / (2 nu) y (width - y); the start-up is the series of Morris et al. (1997,
JCP 136, eq. 21). The 3-D run tests the 2(d+2) coefficient of the viscous term.
Reference set-up: Morris, Fox & Zhu (1997): width 1 mm, nu = 1e-6 m^2/s, force 1e-4 m/s^2,
u_max = 1.25e-5 m/s, Re = 0.0125.
Run: python -m parsph poiseuille --set dim=3
Cost: 2-D, 20 particles across, t_end = 1 s: ~300 particles, ~9,500 steps, ~5 s on one core.
"""

import math
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import param
from parsph.geometry import areas, combine, lattice, volumes, wall_layers
from parsph.physics.model import Physics


@dataclass
class Params:
    dim: int = param(2, choices=(2, 3), help="spatial dimensions")
    width: float = param(1e-3, "m", lo=0.0, lo_open=True, help="plate distance L")
    nu: float = param(1e-6, "m^2/s", lo=0.0, lo_open=True, help="kinematic viscosity")
    force: float = param(1e-4, "m/s^2", help="body force per unit mass along x")
    dx: float = param(5e-5, "m", lo=0.0, lo_open=True, help="particle spacing")
    h_over_dx: float = param(2.5, lo=1.0, hi=3.0, help="smoothing length over spacing")
    kernel: str = param("cubic", choices=("wendland", "cubic"), help="smoothing kernel")
    c0: float = param(0.01, "m/s", lo=0.0, lo_open=True, help="speed of sound")
    wall: str = param("adami", choices=("dynamic", "adami"), help="boundary treatment")
    t_end: float = param(1.0, "s", lo=0.0, help="end time (steady after ~0.5 L^2/nu)")


def exact(y, p):
    """Steady velocity u(y) (m/s), y from the lower plate (m)."""
    return p.force / (2.0 * p.nu) * y * (p.width - y)


class Poiseuille(Case):
    Params = Params
    output_every = 0.25

    def periodic_length(self):
        """Streamwise (and spanwise) period: a whole number of spacings, >= 3 supports."""
        return self.p.dx * math.ceil(3 * 2 * self.p.h_over_dx + 0.5)

    def physics(self):
        p = self.p
        return Physics(dim=p.dim, dx=p.dx, h_over_dx=p.h_over_dx, kernel=p.kernel, c0=p.c0, nu=p.nu, gx=p.force,
                       wall=p.wall, delta=0.1, ddt="molteni", rho0=1000.0)

    def _box(self):
        lx = self.periodic_length()
        return (0.0, 0.0, 0.0), (lx, self.p.width, lx if self.p.dim == 3 else 0.0)

    def domain(self):
        lo, hi = map(list, self._box())
        margin = (math.ceil(2 * self.p.h_over_dx) + 1) * self.p.dx
        lo[1] -= margin
        hi[1] += margin
        return Domain(tuple(lo), tuple(hi), (True, False, self.p.dim == 3))

    def particles(self, region=None):
        p = self.p
        lo, hi = self._box()
        fluid = lattice(lo, hi, p.dx, p.dim, region)
        closed = [(False, False), (True, True), (False, False)][:p.dim]
        walls = wall_layers(lo, hi, p.dx, math.ceil(2 * p.h_over_dx), p.dim, closed, region)
        x, ids, kind = combine(fluid, walls)
        rho = np.full(len(x), 1000.0)
        return Initial(id=ids, x=x, v=np.zeros_like(x), rho=rho,
                       mass=rho * volumes(p.dim, fluid, walls), kind=kind,
                       area=areas(fluid, walls))
