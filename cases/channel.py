"""3-D turbulent free-surface channel over a smooth bed (the seed's first application).

Physics: water of depth H over a flat bed of boundary particles (surface z = 0), periodic
along x (streamwise, Lx = lx H) and y (spanwise, Ly = ly H), free surface on top, driven by
gravity along a slope theta: the along-bed part g sin(theta) drives the flow (a body force,
Physics.fx), the bed-normal part g cos(theta) is the hydrostatic gravity (-z) that the walls
and the density diffusion balance. In equilibrium the bed stress is rho u_tau^2 with
u_tau^2 = g H sin(theta). The Reynolds number Re_tau = u_tau H / nu sets nu.
Start: the averaged log-law profile u(z) = u_tau (ln(z u_tau / nu) / kappa + C) (u+ = z+ in
the sublayer), the still water's density (parsph/physics/still_water.py: the Tait EOS in
hydrostatic equilibrium, which the discrete equations keep), no perturbation (the seed's
initial condition); option
`perturbation`: streamwise rolls v = dpsi/dz, w = -dpsi/dy with
psi = A u_tau H / (2 pi k) sin(2 pi k y / Ly) sin(pi z / H)^2 (1 + cos(2 pi x / Lx)) / 2,
divergence free, zero at the bed and the surface, k = 2 pairs across the span.
Bed (`wall_law`): generalised walls with the log-law stress rho u_tau^2 applied to the fluid
next to them (wall_function.py), u_tau from each particle's own velocity (log_law) or from
the velocity sampled h further up, at the seed's point M (sampled, the default); or
no-slip viscous walls (no_slip). The stress's force is rho0 u_tau^2 times the bed's area on
any arrangement of the water: each particle of the bed's first row carries its cell's area,
shared out over its fluid neighbours (physics/walls.py; the bed is submerged, so every wall
with fluid neighbours is wet, Physics.wall_wet_layer 0). At H / dx = 12 (2H x 1H, 4-12 s)
the bed stress is 0.984 of rho g H sin(theta) with the sampled velocity and 1.012 with the
particle's own (docs/validation/channel.md, "The wall function's area"); the sampled one
stays the default (the seed's estimate; the earlier comparison, before the area's share,
had it within 14 % against 35 %).
Pressure (`still_pressure`, on by default): the momentum equation's pressure term sees
p - rho0 g cos(theta) (H - z), the still water's pressure taken out, and its gradient acts
exactly (momentum.py). Without it the symmetric SPH pressure term on the sliding particle
layers carries the bed's stress itself (its error scales with the 1 kPa it sees, the bed
stress is 1 Pa) and every run became a plug (docs/validation/channel.md): the particles'
arrangement resists shear like an elastic solid, and the start's rolls reverse within 0.3 s
where with the subtraction they decay as the viscosities let them
(tests/validation/test_channel_rolls.py).
Eddy viscosity (`sgs_length`): with `mixing` (the default) nu_T = l^2 |S| with l the larger
of Cs h and the open-channel mixing length kappa z sqrt(1 - z/H) (turbulence.py; Nezu &
Nakagawa 1993), a mixing-length closure over the depth as in Violeau & Issa (2007, Int. J.
Numer. Meth. Fluids 53:277) and the mixing-length SPS of Shi et al. (2019, Math. Probl. Eng.
1573049); with `smagorinsky` the seed's LES, nu_T = (Cs h)^2 |S|. Why the mixing length is
the default (docs/validation/channel.md, "The channel's default eddy viscosity"): at the
seed's size Smagorinsky's nu_T is 15-500 times below kappa u_tau z (1 - z/H), the resolved
motion is particle noise that carries 37 % of the shear stress's balance at z = H/4 and
under 10 % above mid-depth, so the bed stress falls to 0.60 of rho g H sin(theta) by 10 s
(on the wall function before its lattice share, which read 4 % low) and the water
accelerates (0.11 u_tau/s) with a relaxation time of the order of 1,000 s; the mixing
length carries the balance from the start (bed stress 0.97-0.99 over the first
1.5 s) and keeps the log law within 0.3 % above y+ = 100 (H / dx = 12), with no resolved
fluctuations: the intensities are then not the model's to give.
Numerical options (defaults as the validation page's runs): `h_over_dx`, `delta` (density
diffusion), `shifting` (particle shifting A), `renormalise` (corrected continuity).
Why Re_tau = 1000 at H / dx = 24: the first fluid layer sits at delta = dx/2, delta+ = 21
(above the sublayer's 11), and the sampling height of the seed's wall function
Delta + delta ~ 1.8 dx is at y+ = 75, in the log layer (y+ > 30); the log layer then spans
30 < y+ < 0.2 Re_tau = 200, four particle layers.
Default: H = 0.1 m, sin(theta) = 1e-3 (slope 0.0573 deg, u_tau = 0.0313 m/s, nu = 3.1e-6
m^2/s), Lx x Ly = 4H x 2H, 24 x 96 x 48 = 110,592 fluid particles (the seed's 105,000),
U_bulk ~ 20 u_tau (Froude 0.6), c0 = 10 max(U_surface, sqrt(g H)).
Reference: log law kappa = 0.41, C = 5.2; Nezu & Nakagawa (1993) intensities; DNS in
../shared/data/channel_mkm and channel_hoyas_jimenez.
Run: mpirun -n 2 python -m parsph channel
Time step: CFL 0.3 on h / (c0 + max|u|), nu_T renewed every 4 steps (`cfl`, `strain_every`):
from CFL 0.2 to 0.42 and with nu_T every step or every 4, the figures at H / dx = 12 to 6 s
(bed stress, fluctuation energy, pressure noise, the rolls at 2 s) stay within the spread of
twins a 5 % step apart; at 0.5 the pressure noise grows (docs/validation/channel.md, "The
time step and the eddy viscosity's renewal"). 1.7 times less wall time than CFL 0.2 with nu_T
every step.
Cost: one eddy turnover H / u_tau = 3.2 s is about 21,000 steps at CFL 0.3 (c0 = 9.9 m/s),
2.6e9 particle-steps at the seed's size, about 1 h on 2 ranks (6.1 steps/s, 7.6e5
particle-steps/s, on session 25's slower machine); the default t_end = 30 s is about 9
turnovers, 9 h. At H / dx = 12 on 2H x 1H (4,320 particles) a simulated second is about
45 s on one core (docs/performance.md: the still water's powers once a row).
"""

import math
from dataclasses import dataclass

import numpy as np

from parsph.case import Case, Domain, Initial
from parsph.config import ConfigError, param
from parsph.geometry import areas, combine, lattice, still_water_density, volumes, wall_layers
from parsph.physics.model import Physics
from parsph.physics.wall_function import C_LOG, KAPPA, Y_PLUS_SUBLAYER
from parsph.probes import PointProbe
from parsph.statistics import PlaneAverages

G = 9.81
RHO0 = 1000.0


@dataclass
class Params:
    depth: float = param(0.1, "m", lo=0.0, lo_open=True, help="water depth H")
    slope: float = param(math.degrees(math.asin(1e-3)), "deg", lo=0.0, hi=89.0, lo_open=True,
                         help="bed slope theta (u_tau^2 = g H sin theta)")
    re_tau: float = param(1000.0, lo=10.0, hi=1e6, help="friction Reynolds number u_tau H / nu")
    dx: float = param(0.1 / 24, "m", lo=0.0, lo_open=True, help="particle spacing")
    lx: float = param(4.0, "H", lo=0.5, hi=64.0, help="streamwise period over H")
    ly: float = param(2.0, "H", lo=0.5, hi=64.0, help="spanwise period over H")
    cs: float = param(0.12, lo=0.0, hi=1.0, help="Smagorinsky constant (0: none; the mixing"
                  " length stays with sgs_length = mixing)")
    h_over_dx: float = param(1.3, lo=1.0, hi=2.5, help="smoothing length over the spacing (the"
                             " bed is ceil(2 h / dx) layers deep)")
    still_pressure: bool = param(True, help="subtract the still water's pressure"
                                 " rho0 g cos(theta) (H - z) in the pressure term and apply its"
                                 " gradient exactly (momentum.py)")
    sgs_length: str = param("mixing", choices=("mixing", "smagorinsky"),
                            help="eddy-viscosity length: the larger of Cs h and the open-channel"
                                 " mixing length kappa z sqrt(1 - z/H), or Cs h alone (the"
                                 " seed's LES)")
    wall_law: str = param("sampled", choices=("log_law", "sampled", "no_slip"),
                          help="bed: log-law stress from each particle's own velocity, from"
                               " the velocity sampled h further up (the seed's point M), or"
                               " no-slip viscous walls")
    delta: float = param(0.1, lo=0.0, hi=1.0, help="density diffusion coefficient (Fourtakas'"
                         " delta-SPH, continuity.py)")
    renormalise: bool = param(False, help="Bonet-Lok corrected velocity divergence in the"
                              " continuity equation (correction.py)")
    shifting: float = param(0.0, lo=0.0, hi=10.0, help="particle shifting coefficient A (0: off;"
                            " parsph/physics/shifting.py)")
    perturbation: float = param(0.0, "u_tau", lo=0.0, hi=5.0,
                                help="amplitude of the divergence-free start-up rolls")
    c0: float = param(0.0, "m/s", lo=0.0, help="speed of sound (0: 10 max(U_surface, sqrt(gH)))")
    cfl: float = param(0.3, lo=0.0, hi=1.0, lo_open=True, help="time-step safety factor")
    strain_every: int = param(4, lo=1, hi=64, help="nu_T renewed every this many steps (the"
                              " strain rate of the force pass, one sweep per step)")
    stats_start: float = param(10.0, "s", lo=0.0, help="start of the averaging (statistics.h5)")
    t_end: float = param(30.0, "s", lo=0.0, help="end time")


def friction_velocity(p):
    """u_tau = sqrt(g H sin theta) (m/s)."""
    return math.sqrt(G * p.depth * math.sin(math.radians(p.slope)))


def viscosity(p):
    """nu = u_tau H / Re_tau (m^2/s)."""
    return friction_velocity(p) * p.depth / p.re_tau


def log_law(z, u_tau, nu):
    """Mean velocity (m/s) at height z (m) above a smooth bed: u+ = z+ below z+ = 11.06,
    u+ = ln(z+) / kappa + C above."""
    zp = np.maximum(np.asarray(z, dtype=np.float64), 0.0) * u_tau / nu
    safe = np.maximum(zp, Y_PLUS_SUBLAYER)
    return u_tau * np.where(zp < Y_PLUS_SUBLAYER, zp, np.log(safe) / KAPPA + C_LOG)


class Channel(Case):
    Params = Params
    output_every = 0.5
    probe_every = 0.01

    def __init__(self, params):
        super().__init__(params)
        if params.dx > params.depth / 8:
            raise ConfigError(f"parameter 'dx' = {params.dx:g} is out of range; allowed: at most "
                              f"depth / 8 = {params.depth / 8:g} m (8 layers over the depth)")
        for name in ("lx", "ly"):
            length = getattr(params, name) * params.depth
            support = 2.0 * params.h_over_dx * params.dx
            if length < 3.0 * support:
                raise ConfigError(f"parameter {name!r} = {getattr(params, name):g} is out of "
                                  f"range; allowed: at least {3 * support / params.depth:g}"
                                  f" (3 kernel supports)")

    def layers(self):
        return math.ceil(2 * self.p.h_over_dx)

    def sound_speed(self):
        p = self.p
        if p.c0 > 0.0:
            return p.c0
        surface = float(log_law(p.depth, friction_velocity(p), viscosity(p)))
        return 10.0 * max(surface, math.sqrt(G * p.depth))

    def physics(self):
        p = self.p
        theta = math.radians(p.slope)
        return Physics(dim=3, dx=p.dx, h_over_dx=p.h_over_dx,
                       c0=self.sound_speed(), nu=viscosity(p),
                       gz=-G * math.cos(theta), fx=G * math.sin(theta), wall="adami",
                       les=p.cs > 0.0 or p.sgs_length == "mixing", cs=p.cs, delta=p.delta,
                       ddt="fourtakas", shifting=p.shifting,
                       renormalise=p.renormalise,
                       mixing_depth=p.depth if p.sgs_length == "mixing" else 0.0,
                       still_depth=p.depth if p.still_pressure else 0.0,
                       wall_law=p.wall_law != "no_slip",
                       wall_sample=1.0 if p.wall_law == "sampled" else 0.0,
                       cfl=p.cfl, strain_every=p.strain_every)

    def extent(self):
        p = self.p
        return (p.lx * p.depth, p.ly * p.depth, p.depth)

    def domain(self):
        lx, ly, depth = self.extent()
        m = (self.layers() + 1) * self.p.dx
        # slabs along the stream (the room above the surface can make z the longest axis)
        return Domain((0.0, 0.0, -m), (lx, ly, 2.0 * depth), (True, True, False), outflow=True,
                      slab_axis=0)

    def particles(self, region=None):
        p = self.p
        lx, ly, depth = self.extent()
        fluid = lattice((0.0, 0.0, 0.0), (lx, ly, depth), p.dx, 3, region)
        bed = wall_layers((0.0, 0.0, 0.0), (lx, ly, depth), p.dx, self.layers(), 3,
                          [(False, False), (False, False), (True, False)], region)
        x, ids, kind = combine(fluid, bed)
        theta = math.radians(p.slope)
        rho = still_water_density(np.maximum(depth - x[:, 2], 0.0) * (kind == 0), RHO0,
                                  self.sound_speed(), 7.0, G * math.cos(theta))
        v = np.zeros_like(x)
        u_tau = friction_velocity(p)
        wet = kind == 0
        v[wet, 0] = log_law(x[wet, 2], u_tau, viscosity(p))
        if p.perturbation > 0.0:
            v[wet, 1:] += self.rolls(x[wet])
        return Initial(id=ids, x=x, v=v, rho=rho, mass=RHO0 * volumes(3, fluid, bed), kind=kind,
                       area=areas(fluid, bed))

    def rolls(self, x):
        """(v, w) of the start-up rolls at positions x (see the module docstring)."""
        p = self.p
        lx, ly, depth = self.extent()
        k = 2.0
        amp = p.perturbation * friction_velocity(p) * depth / (2.0 * math.pi * k)
        ay = 2.0 * math.pi * k / ly
        az = math.pi / depth
        mod = 0.5 * (1.0 + np.cos(2.0 * math.pi * x[:, 0] / lx))
        sy, cy = np.sin(ay * x[:, 1]), np.cos(ay * x[:, 1])
        sz = np.sin(az * x[:, 2])
        # psi = amp sy sz^2 mod: v = dpsi/dz, w = -dpsi/dy
        v = amp * sy * 2.0 * sz * np.cos(az * x[:, 2]) * az * mod
        w = -amp * ay * cy * sz * sz * mod
        return np.column_stack([v, w])

    def statistics(self):
        """Profiles over the depth in bins of one spacing, up to 1.25 H, every 0.01 s."""
        lx, ly, depth = self.extent()
        bins = round(1.25 * depth / self.p.dx)
        return PlaneAverages(lo=0.0, hi=bins * self.p.dx, bins=bins, start=self.p.stats_start,
                             every=0.01, wall_area=lx * ly, rho0=RHO0)

    def probes(self):
        lx, ly, depth = self.extent()
        return [PointProbe(f"u_{frac:g}H", (0.5 * lx, 0.5 * ly, frac * depth))
                for frac in (0.1, 0.5, 0.9)]
