"""The step loop: drift -> migrate -> halo -> sort -> passes -> correct -> output.

One code path for every number of ranks: serial runs are one-rank runs whose halo is the
periodic images. Physics passes (parsph.physics) see arrays only; this module schedules
them and hands the rows to parsph.parallel between passes.
"""

import dataclasses
import json
import logging
import math
import time
from pathlib import Path

import numpy as np

from . import __version__
from .config import ConfigError
from .geometry import Region
from .integrator import correct, drift_predict, rate_maxima, time_step
from .io import hdf5
from .joined import Joined
from .kernels import NAMES as KERNELS
from .kernels import sigma
from .memory import peak_rss, rss_now
from .neighbours import Grid, build
from .parallel.decomposition import (
    Slabs,
    balanced_faces,
    check_fits,
    column_histogram,
    imbalance,
    predicted_imbalance,
)
from .parallel.halo import Halo
from .particles import FLUID, HALO_LATE, STATE, Particles, fluid_prefix
from .physics.continuity import DDT
from .physics.eos import pressure_pass
from .physics.forces import force_evaluation
from .physics.records import Carried, Model, Rates, cells_of, rows_of
from .physics.still_water import with_still_water
from .physics.turbulence import eddy_viscosity_pass
from .physics.wall_function import mode as wall_mode
from .physics.walls import one_layer_sum, wall_pass

log = logging.getLogger(__name__)

# Costs for balance_cost = "work", in visits of one candidate neighbour by a fluid row's
# sweep. Measured on the dam break at dx = 0.04 m (1 rank, the force and wall passes timed
# over groups of cell columns, at steps 20 and 2,000): a fluid row's force pass takes about
# 24 ns per candidate, a wet wall row's pass 3 ns per candidate (it skips all but the fluid
# ones), and every row about 0.5 us of sort, halo and integration.
WALL_VISIT = 0.13  # a wall row's visit of a candidate, against a fluid row's
ROW_WORK = 20.0  # per-row cost (sort, halo, integration)
WALL_WORK = 0.08  # a wall row against a fluid row before the first cell list (wet or dry)


class RunFailed(RuntimeError):
    """The run cannot go on (NaN, a particle left the domain); raised on every rank."""


class Simulation:
    """A case on the ranks of `comm`: set-up, the step loop and the outputs."""

    def __init__(self, case, run, comm, out_dir):
        self.case = case
        self.run_opts = run
        self.comm = comm
        self.phys = phys = case.physics()
        self.out = Path(out_dir)
        dom = case.domain()
        self.lo = np.array(dom.lo, dtype=np.float64)
        self.hi = np.array(dom.hi, dtype=np.float64)
        self.periodic = tuple(bool(p) for p in dom.periodic)
        self.outflow = bool(dom.outflow)
        self.outflow_count = 0  # fluid particles the outflow removed in this run
        self.grid = Grid.for_domain(self.lo, self.hi, self.periodic, phys.support, phys.dim)
        if run.slab_axis == "auto" and dom.slab_axis is not None:
            self.slab_axis = int(dom.slab_axis)
        elif run.slab_axis == "auto":
            self.slab_axis = int(np.argmax((self.hi - self.lo)[:phys.dim]))
        else:
            self.slab_axis = "xyz".index(run.slab_axis)
            if self.slab_axis >= phys.dim:
                raise ConfigError(f"parameter 'slab_axis' = {run.slab_axis!r}: a {phys.dim}-D "
                                  f"run can only be cut along " + " or ".join("xyz"[:phys.dim]))
        check_fits(int(self.grid.shape[self.slab_axis]), comm.size, self.slab_axis,
                   float(self.grid.size[self.slab_axis]))
        self.kern = KERNELS[phys.kernel]
        self.sig = sigma(self.kern, phys.dim, phys.h)
        # the wall function: a wall counts as wet under wall_wet_layer of one layer of water
        # (physics/walls.py)
        self.wet_sum = phys.wall_wet_layer * phys.rho0 * one_layer_sum(self.kern, phys.h / phys.dx,
                                                                       phys.dim)
        self.b = phys.rho0 * phys.c0 ** 2 / phys.gamma
        self.adami = phys.wall == "adami"
        # the strain rate of the Smagorinsky model is taken in the previous step's force pass
        # (one sweep per step) rather than by a sweep of its own
        self.lagged = phys.les and phys.strain_rate == "previous"
        self.t = 0.0
        self.step = 0
        self.dt = 0.0
        # exclusive wall-clock seconds per phase on this rank (halo waits only under "halo")
        self.timers = {k: 0.0 for k in ("neighbours", "halo", "walls", "strain", "forces",
                                        "integrate", "output")}
        self.evaluations = 0
        self.umax = 0.0
        self.nutmax = 0.0
        self.stop_requested = False  # set by a signal handler on this rank
        self.stop_agreed = False  # some rank asked to stop: all stop after this step
        self.balance_log = []  # (step, time, max/mean load before, faces after) per check
        self.run_id = None  # set by the runner at a start, read from the checkpoint at a restart
        self.nu_t_known = False  # nu_t of the rows is that of the last evaluation (or checkpoint)
        # at a start: (rows generated, rows owned, RSS before the particles, peak RSS)
        self.startup_memory = None

    # -- set-up --------------------------------------------------------------------------------

    def _decompose(self):
        """Slabs of equal width in cells (before the particles are known) and their halo."""
        axis, size = self.slab_axis, self.comm.size
        ncol = int(self.grid.shape[axis])
        faces = (np.arange(size + 1) * ncol) // size
        self.slabs = Slabs(axis, faces, self.periodic[axis], self.comm.rank, size)
        self.halo = Halo(self.comm, self.slabs, self.grid, self.lo, self.hi, self.periodic)

    def load(self, owned, work=None):
        """Cost of every owned row for load balancing: 1 per particle, or with
        balance_cost = "work" the neighbour visits of its passes in the last evaluation
        (`work`, from `_work`, rows in the same order) plus ROW_WORK; before any evaluation,
        1 per fluid and WALL_WORK per wall row."""
        if work is not None and self.run_opts.balance_cost != "particles":
            return work
        return self._cost(owned.kind)

    def _cost(self, kind):
        """Cost of rows of these kinds before any evaluation (see load)."""
        if self.run_opts.balance_cost == "particles":
            return np.ones(len(kind))
        return np.where(kind == FLUID, 1.0, WALL_WORK)

    def _work(self):
        """Cost of every owned row in the last evaluation (for balance_cost "work"), from the
        candidates of its cell's 9 neighbour ranges: a fluid row visits them once per sweep
        (the force pass, and the strain-rate pass unless the strain rate lags a step), a
        wall row at WALL_VISIT in the wall pass of generalised walls where a fluid row is among
        them, and in the continuity of dynamic ones; plus ROW_WORK. Per cell first, then per
        row: made only at balance checks."""
        cl, ps = self.cells, self.ps
        per_cell = (cl.ranges[:, :, 1] - cl.ranges[:, :, 0]).sum(axis=1).astype(np.float64)
        fluid = ps.kind[ps.owned] == FLUID
        cell = cl.cell[ps.owned]
        walls = WALL_VISIT * per_cell
        if self.adami:
            fluid_before = fluid_prefix(ps.kind)
            wet = (fluid_before[cl.ranges[:, :, 1]] - fluid_before[cl.ranges[:, :, 0]]).sum(axis=1)
            walls = np.where(wet > 0, walls, 0.0)
        sweeps = 2.0 if self.phys.les and not self.lagged else 1.0
        return np.where(fluid, sweeps * per_cell[cell], walls[cell]) + ROW_WORK

    def rebalance(self, owned, work=None):
        """Move the slab faces to the quantiles of the load over cell columns (one
        Allreduce of the column histogram), then let the particles follow, neighbour to
        neighbour. `work`: see load. Returns the rows this rank owns afterwards."""
        t0 = time.perf_counter()
        owned = Joined.of(owned).materialise()
        axis = self.slab_axis
        cols = self.grid.coord(owned.x, axis)
        self._move_faces(column_histogram(self.comm, cols, int(self.grid.shape[axis]),
                                          self.load(owned, work)))
        owned = self.halo.migrate(owned, multihop=True)
        self.timers["halo"] += time.perf_counter() - t0
        return owned

    def _column_totals(self, weigh):
        """Per cell column of the slab axis, the sum of weigh(kinds) over the case's initial
        particles: each rank takes its slab's columns one at a time (the case's generator
        with a one-column region, so that never more than a column is in memory), then one
        Allreduce of the column histogram (DESIGN.md section 2)."""
        axis = self.slab_axis
        local = np.zeros(int(self.grid.shape[axis]))
        for c in range(self.slabs.lo, self.slabs.hi):
            init = self.case.particles(Region(self.grid, axis, c, c + 1))
            here = self.grid.coord(init.x, axis) == c
            local[c] = float(np.sum(weigh(init.kind[here])))
        return self.comm.sum(local)

    def _startup_faces(self):
        """Faces balanced on the initial particles' cost before any rank holds its slab's
        particles (_column_totals of the cost)."""
        self._move_faces(self._column_totals(self._cost))

    def _move_faces(self, hist):
        """Faces at the quantiles of the global per-column cost `hist`: whole cell columns
        limit what faces can do, so they move only if that helps."""
        faces = balanced_faces(hist, self.comm.size)
        if predicted_imbalance(hist, faces) < predicted_imbalance(hist, self.slabs.faces):
            self.slabs.faces = faces

    def start(self):
        """Initial particles from the case: the faces are balanced on their cost first
        (_startup_faces), then each rank generates only its slab's particles (the case's
        generators take the region)."""
        self._decompose()
        base = rss_now()
        self._startup_faces()
        region = Region(self.grid, self.slab_axis, self.slabs.lo, self.slabs.hi)
        init = self.case.particles(region)
        mine = self.slabs.owner(self.grid.coord(init.x, self.slab_axis)) == self.comm.rank
        owned = Particles(int(mine.sum()), id=init.id[mine], kind=init.kind[mine],
                          x=init.x[mine], v=init.v[mine], rho=init.rho[mine],
                          mass=init.mass[mine], area=init.area[mine])
        del init, mine
        owned, _ = self._check_positions(Joined.of(owned))
        self._check_wall_area(owned)
        self.n_global = int(self.comm.sum_int([len(owned)])[0])
        generated = len(owned)
        owned = self.rebalance(owned)  # moves nothing unless the outflow removed particles
        # bytes over the interpreter's, before the first evaluation loads the kernels
        self.startup_memory = (generated, len(owned), base, peak_rss())
        self._assemble(owned)
        acc, drho = self._evaluate()
        ps = self.ps
        ps.a[ps.owned] = acc[ps.owned]
        ps.drho[ps.owned] = drho[ps.owned]
        self.dt = self._next_dt()

    def restore(self, path):
        """Continue from a checkpoint written on any number of ranks: each rank reads a
        contiguous block of rows, then the faces are balanced and the rows migrate home.
        Time, step, dt and the rates of the last evaluation come from the file, so the run
        continues bit for bit."""
        self._decompose()
        cols, attrs = hdf5.read_checkpoint(self.comm, path)
        if attrs.get("case") != self.case.name:
            raise ConfigError(f"checkpoint {path} is of case {attrs.get('case')!r}, "
                              f"not {self.case.name!r}")
        owned = Particles(len(cols["id"]), **cols)
        self.t, self.step, self.dt = float(attrs["time"]), int(attrs["step"]), float(attrs["dt"])
        self.umax, self.nutmax = float(attrs["umax"]), float(attrs["nutmax"])
        self.outflow_count = int(attrs.get("outflow", 0))
        self.run_id = attrs.get("run_id") or None
        self.n_global = int(attrs["particles"])
        self._check_restart_particles(attrs)
        self._check_wall_area(owned)
        self._log_changed_physics(attrs)
        self.restored_attrs = attrs  # the rest (statistics) is the runner's
        self.nu_t_known = True
        owned = self.rebalance(owned)
        self._assemble(owned)

    def _check_wall_area(self, owned):
        """Refuse (ConfigError on every rank) a wall function without wetted wall area: the
        case's walls must carry it (Initial.area, parsph.geometry.areas), else the log law
        would have no stress to give."""
        if not self.phys.wall_law:
            return
        if float(self.comm.sum([float(np.sum(owned.area))])[0]) <= 0.0:
            raise ConfigError("parameter 'wall_law' = True needs the case's walls to carry "
                              "their wetted area (Initial.area, from parsph.geometry.areas); "
                              "this case's carry none: allowed with it: wall_law = False")

    def _log_changed_physics(self, attrs):
        """Warn when this run's resolved physics differs from the checkpoint's (a --set, or a
        default that changed in the code since the checkpoint was written): the run goes on
        with this run's, and its answers are no longer those of the run it continues."""
        if "parameters" not in attrs:
            return
        stored = json.loads(attrs["parameters"]).get("physics", {})
        now = dataclasses.asdict(self.phys)
        changed = [f"{k} {stored[k]!r} -> {v!r}" for k, v in now.items()
                   if k in stored and stored[k] != v]
        added = [f"{k} = {v!r}" for k, v in now.items() if k not in stored]
        if changed or added:
            log.warning("the physics differs from the checkpoint's: %s; the run continues with "
                        "this run's", "; ".join(changed + [f"new: {a}" for a in added]))

    def _check_restart_particles(self, attrs):
        """Refuse (ConfigError on every rank) parameters that change the case's particles:
        the checkpoint's rows plus those that left through the outflow must be what the
        case makes with the parameters of this run (a changed spacing, domain or number of
        wall layers would otherwise run on the old particles with the new constants)."""
        made = int(round(float(np.sum(self._column_totals(np.ones_like)))))
        held = self.n_global + self.outflow_count
        if made == held:
            return
        stored = json.loads(attrs["parameters"])["case"] if "parameters" in attrs else {}
        # a parameter newer than the checkpoint had its default there
        before = {f.name: stored.get(f.name, f.default) for f in dataclasses.fields(self.case.p)}
        changed = [f"{k!r} ({v!r} -> {getattr(self.case.p, k)!r})" for k, v in before.items()
                   if getattr(self.case.p, k) != v]
        raise ConfigError(f"the checkpoint holds {held} particles (with the outflow's), the "
                          f"case with this run's parameters makes {made}: parameters that "
                          f"change the particles cannot change on a restart; changed on this "
                          f"restart: {', '.join(changed) or 'none'}")

    # -- one force evaluation ------------------------------------------------------------------

    def _assemble(self, owned):
        """Owned rows after a drift -> owned + halo rows sorted by (cell, id), cell list. The
        rows are joined once, in the sorted order (joined.py)."""
        t0 = time.perf_counter()
        owned = self.halo.migrate(Joined.of(owned))
        rows = self.halo.build(owned)
        t1 = time.perf_counter()
        order, cells = build(self.grid, rows.x, rows.id)
        rows = rows.sorted(order)
        self.halo.reorder(order)
        self.ps, self.cells = rows, cells
        t2 = time.perf_counter()
        self.timers["halo"] += t1 - t0
        self.timers["neighbours"] += t2 - t1

    def _evaluate(self):
        """Pressure, wall and eddy-viscosity passes, late halo updates, force pass."""
        ph, ps, cl = self.phys, self.ps, self.cells
        t0 = time.perf_counter()
        pressure_pass(ps.rho, ps.kind, ps.p, ph.rho0, self.b, ph.gamma, ph.p_background,
                      not self.adami)
        model = self.model()
        rows, cells = with_still_water(rows_of(ps), model), cells_of(cl, self.grid)
        fluid_before = fluid_prefix(ps.kind)
        if self.adami or ph.wall_law:
            wall_pass(rows, cells, model, fluid_before)
        self.timers["walls"] += time.perf_counter() - t0
        late = (("p", "rho", "vw") if self.adami else ()) + (("share",) if ph.wall_law else ())
        if late:
            self._late_update(late)
        lagged = self.lagged
        if ph.les and not (lagged and self.nu_t_known):
            # the first evaluation of a lagged run makes its own nu_T (there is no previous
            # force pass); a restart continues from the checkpoint's nu_T
            t0 = time.perf_counter()
            eddy_viscosity_pass(rows, cells, model, ps.nu_t)
            self.timers["strain"] += time.perf_counter() - t0
            self._late_update(("nu_t",))
        shifting = ph.shifting > 0.0
        if shifting:
            # the neighbours' free-surface flags of the last evaluation (the shift next to a
            # surface is tangential); this evaluation's go to a new array
            self._late_update(("surface",))
        t0 = time.perf_counter()
        # with a lagged strain rate the pass renews nu_T at the steps that are multiples of
        # strain_every (by the step number, so that a restart renews it where a whole run does)
        renew = lagged and self.step % ph.strain_every == 0
        rates = Rates(np.zeros((len(ps), 3)), np.zeros(len(ps)), ps.shift,
                      np.zeros(len(ps)) if renew else ps.nu_t, np.zeros((len(ps), 3)),
                      np.zeros(len(ps), dtype=np.uint8) if shifting else ps.surface)
        force_evaluation(rows, cells, model._replace(strain_in_pass=renew), rates, fluid_before)
        ps.surface = rates.surface
        acc, drho = rates.acc, rates.drho
        self.wall_acc = rates.wall  # rows of self.ps: the force of the walls, for statistics
        if renew:
            ps.nu_t[ps.owned] = rates.nu_t[ps.owned]
        self.nu_t_known = True
        self.timers["forces"] += time.perf_counter() - t0
        self.evaluations += 1
        return acc, drho

    def model(self):
        """The Model record of the passes (records.py) for this evaluation."""
        ph = self.phys
        return Model(dim=ph.dim, h=ph.h, kern=self.kern, sig=self.sig,
                     nu0=ph.nu, rho0=ph.rho0, c0=ph.c0, b=self.b, gamma=ph.gamma,
                     pb=ph.p_background, gx=ph.gx, gy=ph.gy, gz=ph.gz, fx=ph.fx, fy=ph.fy,
                     fz=ph.fz, ddt=DDT[ph.ddt], delta=ph.delta, adami=self.adami,
                     wall_law=wall_mode(ph.wall_law, ph.wall_normal_viscosity), dx=ph.dx,
                     p_floor=ph.p_background if ph.wall_pressure_floor else -math.inf,
                     wall_sample=ph.wall_sample * ph.h, slab_axis=self.slabs.axis,
                     wet_sum=self.wet_sum,
                     shift_a=ph.shifting, shift_u=self.umax, renorm=ph.renormalise,
                     cs=ph.cs, strain_in_pass=False, mixing_depth=ph.mixing_depth,
                     still_depth=ph.still_depth)

    def _late_update(self, names):
        assert set(names) <= set(HALO_LATE)
        t0 = time.perf_counter()
        self.halo.update(self.ps, names)
        self.timers["halo"] += time.perf_counter() - t0

    def _next_dt(self):
        """Global step limit; the same Allreduce carries the not-finite flag and the stop
        request of a signal, so that every rank stops after the same step."""
        ps = self.ps
        amax, umax, numax, bad = rate_maxima(ps.a, ps.v, ps.nu_t, ps.kind, ps.owned)
        amax, umax, numax, bad, stop = self.comm.max([amax, umax, numax, bad,
                                                      float(self.stop_requested)])
        self.stop_agreed = stop > 0
        if bad:
            raise RunFailed(f"a velocity or acceleration is not finite at step {self.step}, "
                            f"t = {self.t:.6g} s (the run blew up; try a smaller cfl or larger c0)")
        self.umax = umax
        self.nutmax = numax
        return time_step(self.phys.cfl, self.phys.h, self.phys.c0, self.phys.nu, amax, umax, numax)

    def _check_positions(self, owned):
        """Collective check of the owned rows after a drift: every position finite and
        inside the domain. With the domain's outflow, fluid rows outside it (along a
        non-periodic axis) are removed, counted and logged; anything else outside fails the
        run. Returns the rows kept and which of the rows given they are (None: all)."""
        x = owned.x
        walled = [ax for ax in range(self.phys.dim) if not self.periodic[ax]]
        # the row masks only when a row may be out (almost never): whole-array tests first,
        # as a per-row reduction over the (n, 3) array costs 15 times more
        if len(x) and (not np.isfinite(x).all() or any(
                x[:, ax].min() < self.lo[ax] or x[:, ax].max() > self.hi[ax] for ax in walled)):
            finite = np.all(np.isfinite(x), axis=1)
            outside = np.zeros(len(owned), dtype=bool)
            for ax in walled:
                outside |= (x[:, ax] < self.lo[ax]) | (x[:, ax] > self.hi[ax])
            leaving = outside & finite & (owned.kind == FLUID) if self.outflow else \
                np.zeros_like(outside)
            bad = ~finite | (outside & ~leaving)
        else:
            leaving = bad = np.zeros(len(x), dtype=bool)
        first = float(owned.id[bad].min()) if bad.any() else math.inf
        # one Allreduce a step: the first bad id and whether any rank has rows leaving
        lost, none_leaving = self.comm.min([first, 0.0 if np.any(leaving) else 1.0])
        if math.isfinite(lost):
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                log.error("particle %d is at %s, outside the domain %s..%s",
                          int(owned.id[i]), owned.x[i].tolist(), self.lo.tolist(), self.hi.tolist())
            raise RunFailed(f"particle {int(lost)} left the domain at step {self.step}, "
                            f"t = {self.t:.6g} s")
        if none_leaving:
            return owned, None
        gone = int(self.comm.sum_int([int(np.count_nonzero(leaving))])[0])
        self.n_global -= gone
        self.outflow_count += gone
        if self.comm.is_root:
            log.info("outflow: %d fluid particle(s) left the domain at t = %.6g s "
                     "(%d so far)", gone, self.t + self.dt, self.outflow_count)
        return owned.restrict(~leaving), ~leaving

    # -- the step ------------------------------------------------------------------------------

    def advance(self):
        ps, dt = self.ps, self.dt
        wall_density = not self.adami
        t0 = time.perf_counter()
        drift_predict(rows_of(ps), Carried(ps.a, ps.drho, ps.shift), dt, wall_density)
        every = self.run_opts.balance_every
        check = every and self.comm.size > 1 and (self.step + 1) % every == 0
        work = self._work() if check and self.run_opts.balance_cost == "work" else None
        # the old cell list and wall force are remade by the next evaluation; the owned rows
        # stay where they are until the next sort copies them (joined.py)
        self.ps = self.cells = self.wall_acc = None
        self.halo.wrap(ps.x)  # the halo rows too: they are dropped
        owned = Joined(ps, ps.owned, STATE)
        del ps
        owned, kept = self._check_positions(owned)
        if kept is not None and work is not None:
            work = work[kept]  # the rows the outflow removed leave the balance too
        self.timers["integrate"] += time.perf_counter() - t0
        if check:
            load = imbalance(self.comm, float(np.sum(self.load(owned, work))))
            if load > self.run_opts.balance_threshold:
                owned = self.rebalance(owned, work)
            self.balance_log.append((self.step + 1, self.t + self.dt, load,
                                     self.slabs.faces.tolist()))
        self._assemble(owned)
        acc, drho = self._evaluate()
        ps = self.ps
        t0 = time.perf_counter()
        correct(rows_of(ps), Carried(ps.a, ps.drho, ps.shift), Carried(acc, drho, ps.shift), dt,
                wall_density, self.phys.rho0)
        self.t += dt
        self.step += 1
        self.dt = self._next_dt()
        self.timers["integrate"] += time.perf_counter() - t0

    # -- outputs -------------------------------------------------------------------------------

    def attrs(self):
        return {"time": self.t, "step": self.step, "dt": self.dt, "dim": self.phys.dim,
                "case": self.case.name, "parameters": self.parameters_json(),
                "version": __version__, "umax": self.umax, "nutmax": self.nutmax,
                "run_id": self.run_id or "", "outflow": self.outflow_count}

    def parameters_json(self):
        return json.dumps({"case": dataclasses.asdict(self.case.p),
                           "run": dataclasses.asdict(self.run_opts),
                           "physics": dataclasses.asdict(self.phys),
                           "ranks": self.comm.size}, sort_keys=True)

    def refresh_pressure(self):
        """p from the corrected densities (the force pass saw the predicted ones)."""
        ph, ps = self.phys, self.ps
        pressure_pass(ps.rho, ps.kind, ps.p, ph.rho0, self.b, ph.gamma, ph.p_background,
                      not self.adami)

    def column_sums(self, rows, values, groups=None, ngroups=1):
        """Global sums over the owned rows selected by the mask `rows` of `values` (one
        row or (one, k) per selected row), per group if `groups` (0 .. ngroups - 1) is given:
        the same bits on any number of ranks (Slabs.column_sums). Returns (ngroups, k)."""
        return self.slabs.column_sums(self.comm, self.cells.global_coord(rows, self.slab_axis),
                                      values, groups, ngroups)

    def diagnostics(self):
        """Global (particles, mass, kinetic energy, max|u|, max nu_t, imbalance); the sums
        have the same bits on any number of ranks."""
        ps = self.ps
        o = ps.owned
        fluid = (ps.kind[o] == FLUID).astype(np.float64)
        ke = 0.5 * fluid * ps.mass[o] * np.sum(ps.v[o] ** 2, axis=1)
        n, mass, ke = self.column_sums(o, np.column_stack([np.ones(len(ke)), ps.mass[o], ke]))[0]
        return {"particles": int(n), "mass": mass, "kinetic_energy": ke, "max_u": self.umax,
                "max_nu_t": self.nutmax, "imbalance": imbalance(self.comm, int(np.count_nonzero(o)))}

