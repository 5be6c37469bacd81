"""The physical and numerical model of a run, as a case resolves it from its parameters.

Every field is validated (parsph.config.check) when the object is made. Units are SI.
"""

from dataclasses import dataclass

from ..config import check, param
from ..kernels import NAMES as KERNELS


@dataclass
class Physics:
    dim: int = param(3, "-", choices=(2, 3), help="spatial dimensions")
    dx: float = param(0.01, "m", lo=0.0, lo_open=True, help="initial particle spacing")
    h_over_dx: float = param(1.3, "-", lo=0.5, hi=3.0, help="smoothing length over spacing")
    kernel: str = param("wendland", choices=tuple(KERNELS), help="smoothing kernel")
    rho0: float = param(1000.0, "kg/m^3", lo=0.0, lo_open=True, help="reference density")
    c0: float = param(30.0, "m/s", lo=0.0, lo_open=True, help="numerical speed of sound")
    gamma: float = param(7.0, "-", lo=1.0, hi=10.0, help="Tait exponent")
    p_background: float = param(0.0, "Pa", lo=0.0, help="background pressure added by the EOS")
    nu: float = param(1e-6, "m^2/s", lo=0.0, help="laminar kinematic viscosity")
    gx: float = param(0.0, "m/s^2", help="gravity (body force per unit mass in hydrostatic"
                                          " balance: walls and density diffusion see it), x")
    gy: float = param(0.0, "m/s^2", help="gravity, y")
    gz: float = param(0.0, "m/s^2", help="gravity, z")
    fx: float = param(0.0, "m/s^2", help="body force per unit mass without a hydrostatic balance"
                                         " (a slope's along-bed gravity), x")
    fy: float = param(0.0, "m/s^2", help="the same, y")
    fz: float = param(0.0, "m/s^2", help="the same, z")
    les: bool = param(False, help="Smagorinsky eddy viscosity on/off")
    cs: float = param(0.12, "-", lo=0.0, hi=1.0, help="Smagorinsky constant")
    strain_rate: str = param("previous", choices=("current", "previous"),
                             help="LES: strain rate of this step (a neighbour sweep of its own"
                                  " before the force pass) or of the previous step's force"
                                  " pass (one sweep per step, nu_T one step late)")
    strain_every: int = param(1, "-", lo=1, hi=64,
                              help="LES with strain_rate = previous: the force pass takes the"
                                   " strain rate, and nu_T is renewed, every this many steps"
                                   " (at the steps that are multiples of it); in between the"
                                   " particles keep their nu_T")
    mixing_depth: float = param(0.0, "m", lo=0.0,
                                help="LES: depth H of a bed mixing length kappa z sqrt(1 - z/H)"
                                     " over a flat bed at z = 0, used where it exceeds Cs h"
                                     " (turbulence.py; 0: the length is Cs h)")
    still_depth: float = param(0.0, "m", lo=0.0,
                               help="momentum: the pressure term sees p - rho0 |g| (H - z) below"
                                    " z = H, the still water's pressure, whose gradient acts"
                                    " exactly (momentum.py; 0: off)")
    delta: float = param(0.1, "-", lo=0.0, hi=1.0, help="density diffusion coefficient")
    ddt: str = param("fourtakas", choices=("none", "molteni", "fourtakas"),
                     help="density diffusion term")
    wall: str = param("dynamic", choices=("dynamic", "adami"), help="boundary treatment")
    wall_law: bool = param(False, help="log-law wall function for the wall shear stress"
                                       " (wall_function.py) instead of no-slip viscosity")
    wall_normal_viscosity: bool = param(True, help="with wall_law: keep the wall-normal part"
                                                    " of the fluid-wall viscous force")
    wall_sample: float = param(0.0, "h", lo=0.0, hi=2.0,
                               help="with wall_law: sample the velocity this far beyond each"
                                    " fluid particle next to a wall (the seed's point M;"
                                    " 0: the particle's own velocity)")
    wall_wet_layer: float = param(0.0, "-", lo=0.0, hi=1.0,
                                  help="with wall_law: a wall particle counts as wet (all its"
                                       " area sheds the stress) under this fraction of one"
                                       " layer of water, in part below it (walls.py; 0: every"
                                       " wall with fluid neighbours, for a submerged bed)")
    wall_pressure_floor: bool = param(False, help="generalised walls: floor the extrapolated wall"
                                                  " pressure at p_background (no wall tension)")
    cfl: float = param(0.2, "-", lo=0.0, hi=1.0, lo_open=True, help="time-step safety factor")
    renormalise: bool = param(False, help="Bonet-Lok corrected velocity divergence in continuity")
    shifting: float = param(0.0, "-", lo=0.0, hi=10.0,
                            help="particle shifting coefficient A (0: off)")

    def __post_init__(self):
        check(self)

    @property
    def h(self):
        """Smoothing length (m)."""
        return self.h_over_dx * self.dx

    @property
    def support(self):
        """Kernel support radius 2h (m)."""
        return 2.0 * self.h

    @property
    def gravity(self):
        return (self.gx, self.gy, self.gz)
