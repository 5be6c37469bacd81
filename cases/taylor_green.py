"""2-D Taylor-Green vortex in a periodic box: decaying vortices with an exact solution.

Physics: u = -u0 cos(2 pi x / L) sin(2 pi y / L), v = u0 sin(2 pi x / L) cos(2 pi y / L),
p = -rho0 u0^2 / 4 (cos(4 pi x / L) + cos(4 pi y / L)), nu = u0 L / re; the velocity decays
as exp(-8 pi^2 nu t / L^2) (exp(-8 pi^2 t / re) for u0 = L = 1).
Reference: Taylor & Green (1937); the SPH benchmark of Adami, Hu & Adams (2013, JCP 241)
and of PySPH's taylor_green example.
Run: python -m parsph taylor_green --set nx=50
Cost: nx = 50, t_end = 1: 2,500 particles, ~2,400 steps, ~10 s on one core.
"""

import math
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import param
from parsph.geometry import lattice
from parsph.particles import FLUID
from parsph.physics.model import Physics
from parsph.probes import Front


@dataclass
class Params:
    re: float = param(100.0, lo=0.0, lo_open=True, help="Reynolds number u0 L / nu")
    u0: float = param(1.0, "m/s", lo=0.0, lo_open=True, help="initial velocity amplitude")
    length: float = param(1.0, "m", lo=0.0, lo_open=True, help="periodic box side L")
    nx: int = param(50, lo=8, hi=2000, help="particles along a side (dx = length / nx)")
    dx: float = param(0.0, "m", lo=0.0, help="particle spacing (0: length / nx)")
    h_over_dx: float = param(1.3, lo=1.0, hi=3.0, help="smoothing length over spacing")
    c0: float = param(10.0, "m/s", lo=0.0, lo_open=True, help="speed of sound (>= 10 u0)")
    p_background: float = param(0.0, "Pa", lo=0.0, help="background pressure")
    shifting: float = param(2.0, lo=0.0, hi=10.0, help="particle shifting coefficient A (0: off)")
    delta: float = param(0.1, lo=0.0, hi=1.0, help="density diffusion coefficient")
    les: bool = param(False, help="Smagorinsky model on/off")
    renormalise: bool = param(True, help="corrected velocity divergence in continuity")
    t_end: float = param(1.0, "s", lo=0.0, help="end time")


def decay(t, p):
    """Exact amplitude factor exp(-8 pi^2 nu t / L^2)."""
    nu = p.u0 * p.length / p.re
    return math.exp(-8.0 * math.pi ** 2 * nu * t / p.length ** 2)


def mode(x, p):
    """The vortex mode (n, 3) at positions x (m): the exact velocity at t = 0 over u0."""
    k = 2.0 * math.pi / p.length
    out = np.zeros_like(x)
    out[:, 0] = -np.cos(k * x[:, 0]) * np.sin(k * x[:, 1])
    out[:, 1] = np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])
    return out


class TaylorGreen(Case):
    Params = Params
    output_every = 0.25

    def spacing(self):
        return self.p.dx if self.p.dx > 0 else self.p.length / self.p.nx

    def physics(self):
        p = self.p
        return Physics(dim=2, dx=self.spacing(), h_over_dx=p.h_over_dx, c0=p.c0,
                       nu=p.u0 * p.length / p.re, p_background=p.p_background, les=p.les,
                       delta=p.delta, ddt="molteni", shifting=p.shifting,
                       renormalise=p.renormalise)

    def domain(self):
        return Domain((0.0, 0.0, 0.0), (self.p.length, self.p.length, 0.0), (True, True, False))

    def particles(self, region=None):
        p = self.p
        dx = self.spacing()
        pts = lattice((0.0, 0.0, 0.0), (p.length, p.length, 0.0), dx, 2, region)
        x = pts.x
        k = 2.0 * math.pi / p.length
        v = p.u0 * mode(x, p)
        rho0 = 1000.0
        pressure = -rho0 * p.u0 ** 2 / 4.0 * (np.cos(2 * k * x[:, 0]) + np.cos(2 * k * x[:, 1]))
        b = rho0 * p.c0 ** 2 / 7.0
        rho = rho0 * (pressure / b + 1.0) ** (1.0 / 7.0)
        mass = np.full(len(x), rho0 * pts.volume(2))
        return Initial(id=pts.index, x=x, v=v, rho=rho, mass=mass,
                       kind=np.full(len(x), FLUID, dtype=np.uint8))

    def probes(self):
        return [Front("x_max", axis=0)]
