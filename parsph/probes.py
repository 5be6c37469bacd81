"""Probes a case declares; sampled on every rank, reduced across ranks (the same bits on any
number of ranks), written by rank 0.

- Front(axis): the largest coordinate of any fluid particle along `axis` (m; or divided by
  `scale`); a surge front.
- Clock(name, factor): the time in a case's own units, t * factor.
- PointProbe(name, point): Shepard-normalised fluid pressure (Pa) and velocity (m/s) at a
  point (parsph.physics.interpolation), and the fluid and solid (wall) fractions there. On a
  wall face a fully wet point sees a fluid fraction of about 1 - solid: post-processing
  tells a wet sensor from one that a few splash particles at the edge of the support
  reach (where the Shepard value is that of one or two particles).
- AreaProbe(name, centre, extent, n): the pressure averaged over a rectangular patch (a
  sensor's face area): n points along each non-zero extent, p = sum over the points of
  sum V W p / sum over the points of sum V W (the patch's fluid-weighted mean), and the mean
  fluid fraction.
- HeightGauge(name, x, y, z0, z1, step): water height (m) on a vertical line from the bed z0
  up: the first height where the interpolated fraction of matter, fluid plus wall
  (sum over fluid and wall rows of V W), falls below 0.5 (linear between samples); z0 when it
  is below 0.5 at the bed. Counting the wall's kernel volume puts the 0.5 crossing of a dry
  bed at the bed itself, so a film one particle thick reads about its thickness (the fluid
  fraction alone never reaches 0.5 in it), and scanning from the bed up reads the water that
  stands on the bed, not a jet or spray above an air gap: what a wire gauge measures.

Each probe turns its partial sums into columns; `columns` gives their names with units.
"""

from dataclasses import dataclass

import numpy as np

from .kernels import NAMES as KERNELS
from .kernels import sigma
from .particles import FLUID
from .physics.interpolation import point_sums


@dataclass
class Front:
    name: str = "front"
    axis: int = 0
    scale: float = 0.0  # > 0: report (front / scale), dimensionless

    def columns(self):
        return [f"{self.name} [{'-' if self.scale > 0 else 'm'}]"]

    def value(self, front):
        return front / self.scale if self.scale > 0 else front


@dataclass
class Clock:
    """Time in the units of the case: t * factor (e.g. T = t sqrt(2 g / a))."""

    name: str
    factor: float

    def columns(self):
        return [f"{self.name} [-]"]


@dataclass
class PointProbe:
    name: str
    point: tuple

    def columns(self):
        return [f"{self.name}_p [Pa]", f"{self.name}_ux [m/s]", f"{self.name}_uy [m/s]",
                f"{self.name}_uz [m/s]", f"{self.name}_fraction [-]",
                f"{self.name}_solid [-]"]

    def points(self):
        return np.array([self.point], dtype=np.float64)

    def values(self, sums):
        s = sums[0]
        if s[0] <= 0.0:
            return [np.nan, np.nan, np.nan, np.nan, 0.0, s[5]]
        return [s[1] / s[0], s[2] / s[0], s[3] / s[0], s[4] / s[0], s[0], s[5]]


@dataclass
class AreaProbe:
    name: str
    centre: tuple
    extent: tuple  # (m) the patch's size along x, y, z; 0 along its normal
    n: int = 5

    def columns(self):
        return [f"{self.name}_p [Pa]", f"{self.name}_fraction [-]"]

    def points(self):
        axes = []
        for c, e in zip(self.centre, self.extent):
            if e > 0.0:
                axes.append(c + e * ((np.arange(self.n) + 0.5) / self.n - 0.5))
            else:
                axes.append(np.array([c]))
        grid = np.meshgrid(*axes, indexing="ij")
        return np.stack([g.ravel() for g in grid], axis=1).astype(np.float64)

    def values(self, sums):
        sw, sp = float(sums[:, 0].sum()), float(sums[:, 1].sum())
        return [sp / sw if sw > 0.0 else np.nan, sw / len(sums)]


@dataclass
class HeightGauge:
    name: str
    x: float
    y: float
    z0: float
    z1: float
    step: float
    axis: int = 2  # the vertical axis: 1 in 2-D, 2 in 3-D

    def columns(self):
        return [f"{self.name} [m]"]

    def heights(self):
        n = int(np.floor((self.z1 - self.z0) / self.step)) + 1
        return self.z0 + self.step * np.arange(n)

    def points(self):
        z = self.heights()
        pts = np.zeros((len(z), 3))
        pts[:, 0] = self.x
        if self.axis == 2:
            pts[:, 1] = self.y
        pts[:, self.axis] = z
        return pts

    def values(self, sums):
        z = self.heights()
        matter = sums[:, 0] + sums[:, 5]
        dry = np.flatnonzero(matter < 0.5)
        if len(dry) == 0:
            return [z[-1]]
        k = int(dry[0])
        if k == 0:
            return [z[0]]
        f0, f1 = matter[k - 1], matter[k]
        return [z[k - 1] + (f0 - 0.5) / (f0 - f1) * (z[k] - z[k - 1])]


class Sampler:
    """Samples a case's probes: one Allreduce of all point sums, one of all fronts."""

    def __init__(self, probes, physics, grid):
        self.probes = list(probes)
        self.grid = grid
        self.phys = physics
        self.kern = KERNELS[physics.kernel]
        self.sig = sigma(self.kern, physics.dim, physics.h)
        blocks = [p.points() for p in self.probes if hasattr(p, "points")]
        self.points = np.concatenate(blocks) if blocks else np.zeros((0, 3))

    def columns(self):
        return [c for p in self.probes for c in p.columns()]

    def sample(self, comm, ps, cells, t, axis):
        """One row of values (the columns of every probe, in order); `axis` is the slab
        axis (parsph.physics.interpolation: the same bits on any number of ranks)."""
        sums = np.zeros((len(self.points), 6))
        if len(self.points):
            columns = np.empty((len(self.points), 3, 6))
            point_sums(self.points, ps.x, ps.v, ps.rho, ps.p, ps.mass, ps.kind, ps.owned,
                       cells.start, cells.lo, cells.dims, self.grid.origin, self.grid.size,
                       self.phys.dim, self.phys.h, self.kern, self.sig, axis, columns)
            columns = comm.sum(columns.ravel()).reshape(columns.shape)
            # the columns in order, the same bits on any number of ranks
            sums = columns[:, 0] + columns[:, 1] + columns[:, 2]
        fronts = [p for p in self.probes if isinstance(p, Front)]
        fluid = ps.owned & (ps.kind == FLUID)
        local = [ps.x[fluid, p.axis].max() if fluid.any() else -np.inf for p in fronts]
        front_values = comm.max(local) if fronts else []
        row, k, f = [], 0, 0
        for p in self.probes:
            if isinstance(p, Front):
                row.append(p.value(float(front_values[f])))
                f += 1
            elif isinstance(p, Clock):
                row.append(t * p.factor)
            else:
                m = len(p.points())
                row.extend(float(v) for v in p.values(sums[k:k + m]))
                k += m
        return row
