"""Named records the Numba passes take instead of long positional argument lists.

Numba compiles namedtuples field by field, so a pass reads `rows.x` or `model.h` at no
cost. Records are made by the scheduler (parsph.simulation) once per evaluation:

- Rows: the particle columns a pass reads (parsph.particles; SI units), with the shifting's
  free-surface flags of the last evaluation (the force pass writes this evaluation's into
  Rates), and the still water's q^(gamma/(gamma-1)) and q^(1/(gamma-1)) at every row
  (still_water.with_still_water; empty where the model has no still water).
- Cells: the cell list (parsph.neighbours): the cell of every row, the 9 row ranges of
  every cell's neighbour columns, and where a point falls: the rank's cell box (first
  global cell, cells per axis) and the global grid (origin, cell size; m).
- Model: the constants of the wall, force and strain-rate passes (SI units; the smoothing
  kernel's id and normalisation, the EOS with its background pressure, gravity and the
  other body force, the boundary and wall-law modes, the floor on the wall pressure).
- Carried: the rates of the last evaluation that the particles carry into the drift and the
  correction (parsph.integrator): du/dt (m/s^2), drho/dt (kg/m^3/s), the shifting rate (m/s).
- Sums: what a fluid row of the force pass collects from both sides of its pairs
  (physics.bands.pair_sums): fluid_before[r], the fluid rows before row r (a fluid row's
  index); the bands of rows (band t is rows bounds[t] to bounds[t + 1], its walk starts at
  row starts[t]); for each band a ring of `window` rows (a power of two; band t's fluid
  row with index i in row t * window + i % window) of the 15 strain-rate sums
  (turbulence.strain_add), the shifting gradient, sum of r . grad W and the sum of V grad W
  over the neighbours at a free surface (shifting.py), the wall
  function's grad psi, nearest wall distance, wall viscous force and share of the wetted
  area (walls.py); and the
  renormalisation matrix (6 components) of every fluid row. An option that is off has no
  rows.
- Rates: the arrays the force pass writes: du/dt (m/s^2), drho/dt (kg/m^3/s), the shifting
  velocity (m/s), with the strain rate taken in the force pass nu_T for the next evaluation
  (m^2/s), the acceleration by the walls (m/s^2) and the free-surface flags (with shifting
  another array than Rows', which the pass reads).

A kernel binds the fields it uses one assignment per line (x = rows.x): under
parallel=True, Numba 0.68 lost the writes to an array bound by a multi-target assignment
(acc, drho, nu_t = rates.acc, rates.drho, rates.nu_t left nu_t unwritten).
"""

from collections import namedtuple

import numpy as np

Rows = namedtuple("Rows", "x v vw rho p mass nu_t kind owned surface area share p_pow rho_pow")
Cells = namedtuple("Cells", "cell ranges lo dims origin size")
Model = namedtuple("Model", [
    "dim", "h", "kern", "sig",  # geometry of the kernel
    "nu0", "rho0", "c0", "b", "gamma", "pb",  # the fluid (pb: background pressure, Pa)
    "gx", "gy", "gz",  # gravity: body force with a hydrostatic balance (walls, diffusion)
    "fx", "fy", "fz",  # body force without one (a slope's along-bed part)
    "ddt", "delta",  # density diffusion
    "adami", "wall_law", "dx",  # walls: generalised boundary, wall-function mode, spacing
    "p_floor",  # generalised walls: lowest wall pressure (Pa; -inf: no floor)
    "wall_sample", "slab_axis",  # wall function: height of M over the particle (m; 0: none)
    "wet_sum",  # wall function: a wall's sum of m_f W_wf under one layer of water (kg/m^3; walls)
    "shift_a", "shift_u", "renorm",  # particle shifting, Bonet-Lok corrected continuity
    "cs", "strain_in_pass",  # Smagorinsky constant; strain rate from this force pass
    "mixing_depth",  # LES: depth of the bed mixing length (m; 0: the length is Cs h)
    "still_depth",  # momentum: depth of the still water whose pressure acts exactly (m; 0: off)
])
Rates = namedtuple("Rates", "acc drho shift nu_t wall surface")
Carried = namedtuple("Carried", "acc drho shift")
Sums = namedtuple("Sums", "fluid_before bounds starts window strain grad wall corr")


NO_ROWS = np.zeros(0)


def rows_of(ps):
    """The Rows record of a Particles set (views, no copies; the still water's powers empty:
    still_water.with_still_water makes them)."""
    return Rows(ps.x, ps.v, ps.vw, ps.rho, ps.p, ps.mass, ps.nu_t, ps.kind, ps.owned, ps.surface,
                ps.area, ps.share, NO_ROWS, NO_ROWS)


def cells_of(cl, grid):
    """The Cells record of a cell list (parsph.neighbours.build) on the global grid."""
    return Cells(cl.cell, cl.ranges, cl.lo, cl.dims, grid.origin, grid.size)
