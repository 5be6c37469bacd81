"""A jet of particles shot through the open end of a 2-D domain: a run that fails (a particle
leaves the domain) or, with `outflow`, one whose outflow removes them (tests/unit/
test_failures.py, tests/mpi/test_load_balance.py)."""
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import param
from parsph.geometry import lattice
from parsph.physics.model import Physics


@dataclass
class Params:
    dx: float = param(0.05, "m", lo=0.0, lo_open=True)
    speed: float = param(50.0, "m/s")
    outflow: bool = param(False)
    t_end: float = param(1.0, "s", lo=0.0)


class Jet(Case):
    Params = Params

    def physics(self):
        return Physics(dim=2, dx=self.p.dx, c0=500.0)

    def domain(self):
        return Domain((0.0, 0.0, 0.0), (1.0, 1.0, 0.0), outflow=self.p.outflow)

    def particles(self, region=None):
        pts = lattice((0.3, 0.3, 0.0), (0.7, 0.7, 0.0), self.p.dx, 2, region)
        x = pts.x
        v = np.zeros_like(x)
        v[:, 0] = self.p.speed
        n = len(x)
        return Initial(id=pts.index, x=x, v=v, rho=np.full(n, 1000.0),
                       mass=np.full(n, 1000.0 * self.p.dx ** 2), kind=np.zeros(n, dtype=np.uint8))
