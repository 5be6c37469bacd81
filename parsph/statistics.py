"""Plane-and-time averages on the fly (a channel's profiles over the depth), without
gathering particles.

A case declares `PlaneAverages` (Case.statistics): bins along one axis, where the averaging
starts and how often it samples. At every sample each rank sums over its owned fluid rows,
volume-weighted (V = m / rho), per bin

    V, V u, V v, V w, V u u, V v v, V w w, V u w, V nu_T, V p,
    V dz, V dz^2, V u dz, V v dz, V w dz        (dz = z - the bin's centre)

and one Allreduce adds the ranks' sums, column by column of the slab axis so that they have
the same bits on any number of ranks (Slabs.column_sums); the run adds the samples from
`start` on. The mean of q in a bin is sum V q / sum V, the Reynolds stresses
<u'u'> = <uu> - <u><u> (time and plane averages). A bin one spacing thick holds the mean
profile's change across it too (near the bed at H / dx = 12 up to 0.4 u_tau rms in u'):
the stresses about the bin's linear mean profile, uu_local = <u'u'> - cov(u, z)^2 / var(z)
and likewise vv, ww, and uw_local = <u'w'> - cov(u, z) cov(w, z) / var(z), take it out
(the fluctuations are uncorrelated with the height within a bin). A window whose first
samples came from a checkpoint without the dz sums has no *_local profiles.

Every sample also gives the flow's bulk figures (bulk velocity, kinetic energy, the
resolved energy of the fluctuations about the plane means, 0.5 rho0 sum over the bins of
V (<u'u'> + <v'v'> + <w'w'>) of this sample, and the wall stress over rho from the force
pass's wall force, parsph.physics.forces),
written from t = 0 to DIR/bulk.csv so that the approach to the steady state shows, and
u_tau = sqrt(<tau_w> / rho0) over the averaging window.

The wall stress is an impulse, not a sample: the walls' force on the fluid oscillates as
the fluid's layers pass over the wall lattice (at U / dx, faster than the samples), so
every step adds dt (W^n + W^{n+1}) / 2 of the global wall force W (one Allreduce of a
number per cell column a step, in runs with statistics only), as the integrator adds it to
the momentum, and a sample reports the impulse since the previous one over rho A and the
time between.

The sums live in the checkpoint (root attributes), so that a run chained over restarts
averages as one; a restart with a later start (`--set stats_start=T`, T after the window's
first sample) opens a new window there instead, as for a run whose transient outlasted its
first guess (the bulk.csv and the wall impulse go on). Files: DIR/statistics.h5 and
DIR/statistics.csv, rewritten at every snapshot and at the end (rank 0).
"""

import logging
from dataclasses import dataclass

import numpy as np

from .particles import FLUID

log = logging.getLogger("parsph")

FIELDS = ("volume", "u", "v", "w", "uu", "vv", "ww", "uw", "nu_t", "p", "dz", "dz2", "udz",
          "vdz", "wdz")
# the fields of the checkpoints written before the dz sums (a chained run goes on without
# the *_local profiles)
OLD_FIELDS = 10
BULK = ["time [s]", "bulk_velocity [m/s]", "kinetic_energy [J]",
        "fluctuation_energy [J]", "wall_stress [m^2/s^2]"]


@dataclass
class PlaneAverages:
    """Bins [lo, hi] along `axis` (m), `bins` of them; averaging from `start` (s), a sample
    every `every` (s); `flow_axis` is the mean flow's direction, `wall_area` (m^2) the area
    of the walls whose shear the wall stress is (the bed), rho0 the reference density."""

    lo: float
    hi: float
    bins: int
    start: float
    every: float
    wall_area: float
    rho0: float = 1000.0
    axis: int = 2
    flow_axis: int = 0

    def edges(self):
        return np.linspace(self.lo, self.hi, self.bins + 1)

    def centres(self):
        e = self.edges()
        return 0.5 * (e[1:] + e[:-1])


class Averager:
    """The running sums of a PlaneAverages spec; see the module docstring."""

    def __init__(self, spec):
        self.spec = spec
        self.sums = np.zeros((spec.bins, len(FIELDS)))
        self.samples = 0
        self.window = [np.nan, np.nan]  # first and last sample time (s)
        self.impulse = 0.0  # integral of the wall force along the flow since t = 0 (N s)
        self.force = np.nan  # the wall force of the last evaluation (sum m a, N)
        self.last = [np.nan, 0.0]  # time and impulse of the previous sample
        self.window_impulse = 0.0  # impulse at the window's first sample
        self.local = True  # the window's sums include the dz sums from its first sample

    def _rows(self, ps, fluid):
        """The rows of the mask `fluid` inside the bins (mask), their bin, volume and
        velocity."""
        spec = self.spec
        k = np.floor((ps.x[:, spec.axis] - spec.lo) / (spec.hi - spec.lo) * spec.bins)
        rows = fluid & (k >= 0) & (k < spec.bins)
        return rows, k[rows].astype(np.int64), ps.mass[rows] / ps.rho[rows], ps.v[rows]

    def evaluated(self, reduce, ps, wall_acc, dt):
        """After a force evaluation (collective): the global wall force along the flow, and
        dt (W_before + W) / 2 added to the impulse (nothing for the first evaluation).
        `reduce` is Simulation.column_sums (sums with the same bits on any rank count)."""
        fluid = ps.owned & (ps.kind == FLUID)
        force = float(reduce(fluid, ps.mass[fluid] * wall_acc[fluid, self.spec.flow_axis])[0, 0])
        if np.isfinite(self.force):
            self.impulse += 0.5 * dt * (self.force + force)
        self.force = force

    def _stress(self, impulse, seconds):
        return -impulse / (self.spec.rho0 * self.spec.wall_area * seconds)

    def sample(self, reduce, ps, t):
        """One sample (collective): the bulk row [t, U_b, KE, KE', tau_w / rho] (tau_w
        averaged since the previous sample; the first sample takes the instant's); the
        profile sums are added from spec.start on. `reduce`: see evaluated."""
        spec = self.spec
        fluid = ps.owned & (ps.kind == FLUID)
        m, v = ps.mass[fluid], ps.v[fluid]
        mass, momentum, ke = reduce(fluid, np.column_stack(
            [m, m * v[:, spec.flow_axis], 0.5 * m * np.sum(v ** 2, axis=1)]))[0]
        rows, k, vol, v = self._rows(ps, fluid)
        u = v[:, spec.flow_axis]
        cross = [ax for ax in range(3) if ax not in (spec.flow_axis, spec.axis)][0]
        vv, w = v[:, cross], v[:, spec.axis]
        dz = ps.x[rows, spec.axis] - spec.centres()[k]
        values = (np.ones_like(u), u, vv, w, u * u, vv * vv, w * w, u * w, ps.nu_t[rows],
                  ps.p[rows], dz, dz * dz, u * dz, vv * dz, w * dz)
        now = reduce(rows, np.column_stack([vol * q for q in values]), k, spec.bins)
        if np.isfinite(self.last[0]) and t > self.last[0]:
            stress = self._stress(self.impulse - self.last[1], t - self.last[0])
        else:
            stress = self._stress(self.force, 1.0)
        self.last = [t, self.impulse]
        vol = np.where(now[:, 0] > 0, now[:, 0], 1.0)
        fluct = 0.5 * spec.rho0 * float(np.sum(now[:, 4] + now[:, 5] + now[:, 6] - (
            now[:, 1] ** 2 + now[:, 2] ** 2 + now[:, 3] ** 2) / vol))
        if t >= spec.start - 1e-12:
            self.sums += now
            self.samples += 1
            if self.samples == 1:
                self.window[0] = t
                self.window_impulse = self.impulse
            self.window[1] = t
        return [t, momentum / mass if mass > 0 else 0.0, ke, fluct, stress]

    def attrs(self):
        """The running sums as checkpoint attributes."""
        return {"stats_sums": self.sums, "stats_samples": self.samples,
                "stats_local": int(self.local),
                "stats_window": np.array(self.window),
                "stats_impulse": np.array([self.impulse, self.force, self.last[0], self.last[1],
                                           self.window_impulse])}

    def restore(self, attrs):
        if "stats_sums" not in attrs:
            return
        sums = np.asarray(attrs["stats_sums"], dtype=np.float64)
        local = bool(attrs.get("stats_local", 1))
        if sums.ndim == 2 and sums.shape[1] == OLD_FIELDS:
            sums = np.hstack([sums, np.zeros((sums.shape[0], len(FIELDS) - OLD_FIELDS))])
            local = False
        if sums.shape != self.sums.shape:
            raise ValueError(f"the checkpoint's statistics have {sums.shape[0]} bins, the case "
                             f"{self.sums.shape[0]}")
        impulse, force, last_t, last_i, window_i = (float(v) for v in attrs["stats_impulse"])
        self.impulse, self.force, self.last = impulse, force, [last_t, last_i]
        window = [float(v) for v in attrs["stats_window"]]
        samples = int(attrs["stats_samples"])
        if samples and self.spec.start > window[0] + 1e-12:
            log.info("statistics: a new averaging window from t = %.6g s (the checkpoint's, "
                     "%.6g-%.6g s with %d samples, is not continued)", self.spec.start,
                     window[0], window[1], samples)
            return
        self.sums = sums.copy()
        self.local = local
        self.samples = samples
        self.window = window
        self.window_impulse = window_i

    def _local(self, out, mean):
        """uu, vv, ww and uw about each bin's linear mean profile (module docstring); where
        a bin's heights do not spread (a lattice's layer) nothing is taken out."""
        width = (self.spec.hi - self.spec.lo) / self.spec.bins
        with np.errstate(invalid="ignore"):
            var_z = mean["dz2"] - mean["dz"] ** 2
            spread = var_z > 1e-12 * width ** 2
            inv = np.where(spread, 1.0 / np.where(spread, var_z, 1.0), 0.0)
            cov = {q: mean[f"{q}dz"] - mean[q] * mean["dz"] for q in ("u", "v", "w")}
        return {"uu_local": out["uu"] - cov["u"] ** 2 * inv,
                "vv_local": out["vv"] - cov["v"] ** 2 * inv,
                "ww_local": out["ww"] - cov["w"] ** 2 * inv,
                "uw_local": out["uw"] - cov["u"] * cov["w"] * inv}

    def profiles(self):
        """{name: array over the bins} of the means and Reynolds stresses (NaN where a bin
        saw no fluid), and the scalars: samples, window, u_tau."""
        s = self.sums
        vol = s[:, 0]
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = {name: s[:, k] / vol for k, name in enumerate(FIELDS) if k > 0}
        out = {"z": self.spec.centres(), "volume": vol,
               "u": mean["u"], "v": mean["v"], "w": mean["w"],
               "uu": mean["uu"] - mean["u"] ** 2, "vv": mean["vv"] - mean["v"] ** 2,
               "ww": mean["ww"] - mean["w"] ** 2, "uw": mean["uw"] - mean["u"] * mean["w"],
               "nu_t": mean["nu_t"], "p": mean["p"]}
        if self.local:
            out.update(self._local(out, mean))
        span = self.window[1] - self.window[0]
        stress = (self._stress(self.last[1] - self.window_impulse, span)
                  if self.samples > 1 and span > 0 else np.nan)
        scalars = {"samples": self.samples, "window": list(self.window), "wall_stress": stress,
                   "u_tau": float(np.sqrt(stress)) if stress >= 0 else np.nan}
        return out, scalars
