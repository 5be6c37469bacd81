"""Wall boundary conditions on fixed boundary particles.

- Dynamic boundary particles (Crespo, Gomez-Gesteira & Dalrymple 2007): walls obey the
  continuity equation and the EOS like fluid, with their own (prescribed) velocity; nothing
  here, see forces.py. Their density is kept >= rho0 so that walls never attract fluid (as
  DualSPHysics does).
- Generalised wall boundary (Adami, Hu & Adams 2012, JCP 231, eq. 27-28): the wall pressure
  is extrapolated from the fluid,

      p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf,

  the wall density follows from p_w through the EOS, and the wall velocity seen by the
  viscous term is mirrored for no slip, u_w~ = 2 u_w - sum_f u_f W_wf / sum_f W_wf.
  With a floor (Physics.wall_pressure_floor) p_w = max(p_w, p_background): the wall pushes
  but never pulls, the rule the dynamic boundaries' density floor applies.
"""

import math

import numba as nb

from . import PAIR_MATH
from ..kernels import w
from ..neighbours import separation
from ..particles import FLUID, WALL
from .eos import tait_density


@nb.njit(cache=True, inline="always")
def seen_velocity(v, vw, b, mirrored):
    """The velocity of neighbour b in the viscous and strain-rate sums: the extrapolated
    no-slip velocity vw of a generalised wall (mirrored), else its own."""
    if mirrored:
        return vw[b, 0], vw[b, 1], vw[b, 2]
    return v[b, 0], v[b, 1], v[b, 2]


@nb.njit(cache=True, parallel=True, fastmath=PAIR_MATH)
def generalised_wall_pass(rows, cells, model, fluid_before):
    """p, rho and vw of every owned wall row from its fluid neighbours (walls at rest:
    a_w = 0; records.py: Rows, Cells, Model), p no lower than model.p_floor. A wall with no
    fluid neighbour gets p = p_background, rho = rho0, vw = v.
    fluid_before[r] counts the fluid rows before row r: a wall whose neighbour ranges hold
    no fluid (most of a tank's walls) is settled without visiting its neighbours."""
    x = rows.x
    v = rows.v
    vw = rows.vw
    rho = rows.rho
    p = rows.p
    kind = rows.kind
    owned = rows.owned
    cell = cells.cell
    ranges = cells.ranges
    h = model.h
    kern = model.kern
    sig = model.sig
    gx = model.gx
    gy = model.gy
    gz = model.gz
    rho0 = model.rho0
    b = model.b
    gamma = model.gamma
    pb = model.pb
    p_floor = model.p_floor
    n = x.shape[0]
    r2max = 4.0 * h * h
    for a in nb.prange(n):
        if not owned[a] or kind[a] != WALL:
            continue
        sw = 0.0
        sp = 0.0
        sr0 = sr1 = sr2 = 0.0
        su0 = su1 = su2 = 0.0
        c = cell[a]
        wet = 0
        for k in range(9):
            wet += fluid_before[ranges[c, k, 1]] - fluid_before[ranges[c, k, 0]]
        for k in range(9 if wet > 0 else 0):
            for f in range(ranges[c, k, 0], ranges[c, k, 1]):
                if kind[f] != FLUID:
                    continue
                rx, ry, rz, r2 = separation(x, a, f)
                if r2 >= r2max:
                    continue
                wf = w(math.sqrt(r2), h, kern, sig)
                sw += wf
                sp += p[f] * wf
                sr0 += rho[f] * rx * wf
                sr1 += rho[f] * ry * wf
                sr2 += rho[f] * rz * wf
                su0 += v[f, 0] * wf
                su1 += v[f, 1] * wf
                su2 += v[f, 2] * wf
        if sw > 0.0:
            pw = max((sp + gx * sr0 + gy * sr1 + gz * sr2) / sw, p_floor)
            vw[a, 0] = 2.0 * v[a, 0] - su0 / sw
            vw[a, 1] = 2.0 * v[a, 1] - su1 / sw
            vw[a, 2] = 2.0 * v[a, 2] - su2 / sw
        else:
            pw = pb
            vw[a, 0] = v[a, 0]
            vw[a, 1] = v[a, 1]
            vw[a, 2] = v[a, 2]
        p[a] = pw
        rho[a] = tait_density(pw, rho0, b, gamma, pb)
