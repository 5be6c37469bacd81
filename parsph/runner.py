"""Drive a Simulation to the end: outputs, probes, checkpoints, signals, progress on rank 0
and the final summary.

Output directory (DESIGN.md §5): CASE.xdmf, snapshots/CASE_NNNNN.h5,
checkpoints/CASE_SSSSSSSS.h5, probes.csv, diagnostics.csv, balance.csv, config.json, and
xdmf/ (the views and connectivity that CASE.xdmf reads, parsph.io.xdmf).

Crash consistency: a continued run first removes what the stopped run wrote after the
checkpoint it continues from (table rows, snapshots and their views, its later
checkpoints, temporaries), so that its outputs end as those of an uninterrupted run.

SIGUSR1 or SIGTERM on any rank makes every rank finish the step it is in, write a snapshot
and a checkpoint, and exit with EXIT_SIGNAL (the request travels in the per-step
Allreduce, so all ranks stop after the same step).
"""

import json
import logging
import math
import re
import signal
import time
import uuid
from pathlib import Path

from .io import hdf5, profiles, xdmf
from .io.tables import Table, widen_faces
from .probes import Sampler
from .simulation import RunFailed
from .statistics import BULK, Averager

log = logging.getLogger(__name__)

EXIT_SIGNAL = 4  # stopped early on a signal, after writing a checkpoint
DIAGNOSTICS = ["time [s]", "step", "dt [s]", "particles", "mass [kg]", "kinetic_energy [J]",
               "max_u [m/s]", "max_nu_t [m^2/s]", "imbalance [-]", "wall [s]"]


def _fmt_eta(seconds):
    seconds = int(max(0, seconds))
    return f"{seconds // 3600}:{seconds % 3600 // 60:02d}:{seconds % 60:02d}"


def progress_line(t, t_end, step, dt, steps, simulated, wall):
    """The progress report at time t (s) of a run to t_end (the share of the whole run, a
    restarted one's too), with the rate and the ETA from the last interval: `steps` steps and
    `simulated` seconds in `wall` seconds, so that the first steps' compilation, a pause or
    a busier machine earlier in the run do not stay in them."""
    frac = t / max(t_end, 1e-300)
    rate = steps / wall if wall > 0 else 0.0
    eta = (t_end - t) * wall / simulated if simulated > 0 else float("nan")
    return (f"t = {t:.5g} s ({100 * min(frac, 1.0):.1f}%)  step {step}  dt = {dt:.3g} s  "
            f"{rate:.1f} steps/s  ETA {_fmt_eta(eta) if eta == eta else '?'}")


def next_on_grid(t, every):
    """The first multiple of `every` (s) after time t: snapshots, probes and checkpoints fall
    on the same times whether or not a run was restarted in between."""
    return (math.floor(t / every + 1e-9) + 1) * every


def numbered(directory, name, digits):
    """{number: path} of the files NAME_<number>.h5 in `directory` (number of >= digits
    digits): the snapshots or checkpoints of case `name`, and not those of a case whose name
    begins with it."""
    pattern = re.compile(re.escape(name) + r"_(\d{%d,})\.h5$" % digits)
    found = {}
    for path in Path(directory).glob(f"{name}_*.h5"):
        m = pattern.match(path.name)
        if m:
            found[int(m.group(1))] = path
    return found


class Runner:
    def __init__(self, sim, out_dir, restart=None):
        self.sim = sim
        self.out = Path(out_dir)
        self.opts = sim.run_opts
        self.name = sim.case.name
        self.restart = restart
        self.snapshots = []  # (time, file relative to out, (fluid rows, wall rows))
        self.next_snapshot = 0  # number of the next snapshot file
        self.balance_written = 0  # entries of sim.balance_log already in balance.csv
        self.fields = None if self.opts.fields == "all" else set(self.opts.fields.split(","))
        self.sampler = Sampler(sim.case.probes(), sim.phys, sim.grid)
        spec = sim.case.statistics()
        self.averager = Averager(spec) if spec is not None else None

    def _prepare_dirs(self):
        comm = self.sim.comm
        if comm.is_root:
            for d in (self.out, self.out / "snapshots", self.out / "checkpoints"):
                d.mkdir(parents=True, exist_ok=True)
        comm.barrier()

    def _write_config(self):
        """config.json: the resolved parameters and the run's id (which checkpoints
        `--restart latest` may take)."""
        if self.sim.comm.is_root:
            config = dict(json.loads(self.sim.parameters_json()), run_id=self.sim.run_id)
            (self.out / "config.json").write_text(json.dumps(config, sort_keys=True) + "\n")

    def _clean_fresh(self):
        """A new run in an existing directory: the snapshots there belong to the run it
        replaces (its tables are overwritten), so they go; checkpoints of earlier runs stay
        on disk, and `--restart latest` passes them by (they have another run id)."""
        for d in ("snapshots", "xdmf"):
            for path in numbered(self.out / d, self.name, 5).values():
                path.unlink()
        for path in self._temporaries():
            path.unlink()
        others = len(numbered(self.out / "checkpoints", self.name, 8))
        if others:
            log.info("%d checkpoint(s) of an earlier run kept in %s (not taken by --restart "
                     "latest)", others, self.out / "checkpoints")

    def _temporaries(self):
        """Files of writes that a crash interrupted (all are written to *.tmp, hidden or
        not, and renamed), each once: pathlib's "*" matches hidden names too."""
        return sorted({p for d in (".", "snapshots", "checkpoints", "xdmf")
                       for pattern in ("*.tmp", ".*.tmp") for p in (self.out / d).glob(pattern)})

    def _clean_restart(self):
        """Continue from a checkpoint at time t, step n: what the run wrote after it (it was
        killed, or this is a restart from an older checkpoint) is dropped, as the continued
        run writes it again: snapshots after t (and unreadable ones), checkpoints of this run
        after step n, temporaries of interrupted writes. Returns the snapshots kept and the
        next snapshot number."""
        sim = self.sim
        kept = []
        after = 0  # the next snapshot number: after every snapshot kept on disk
        views = numbered(self.out / "xdmf", self.name, 5)
        for number, path in sorted(numbered(self.out / "snapshots", self.name, 5).items()):
            try:
                t, counts = hdf5.snapshot_summary(path)
            except hdf5.LegacySnapshot as e:
                log.warning("%s: left out of the XDMF", e)
                after = number + 1
                continue
            except OSError as e:
                log.warning("removing unreadable snapshot %s: %s", path, e)
                t = math.inf
            if t > sim.t + 1e-9 * max(1.0, abs(sim.t)):
                path.unlink()
                if number in views:
                    views[number].unlink()
                continue
            kept.append((number, (t, str(path.relative_to(self.out)), counts)))
            after = number + 1
        for step, path in numbered(self.out / "checkpoints", self.name, 8).items():
            if step > sim.step and path != Path(self.restart):
                try:
                    run_id = hdf5.load_attrs(path).get("run_id")
                except OSError:
                    run_id = sim.run_id  # damaged: one of ours as likely as not
                if run_id == sim.run_id:
                    log.warning("removing checkpoint %s: it is later than the one this run "
                                "continues from", path)
                    path.unlink()
        for path in self._temporaries():
            path.unlink()
        return [entry for _, entry in kept], after

    def snapshot(self):
        sim = self.sim
        t0 = time.perf_counter()
        sim.refresh_pressure()
        rel = f"snapshots/{self.name}_{self.next_snapshot:05d}.h5"
        counts = hdf5.write_snapshot(sim.comm, self.out / rel, sim.ps, sim.attrs(), self.fields)
        self.next_snapshot += 1
        self.snapshots.append((sim.t, rel, counts))
        if sim.comm.is_root:
            xdmf.write(self.out / f"{self.name}.xdmf", self.snapshots, self.fields)
        d = sim.diagnostics()
        if d["particles"] != sim.n_global:
            raise RunFailed(f"particle count changed: {d['particles']} != {sim.n_global}")
        self.diag.row([sim.t, sim.step, sim.dt, d["particles"], d["mass"], d["kinetic_energy"],
                       d["max_u"], d["max_nu_t"], d["imbalance"], time.perf_counter() - self.wall0])
        self.write_statistics()
        sim.timers["output"] += time.perf_counter() - t0
        self.last_snapshot_step = sim.step

    def checkpoint(self):
        """A checkpoint of the present state; then the run's checkpoints beyond the newest
        keep_checkpoints are removed (never the one just written)."""
        sim = self.sim
        t0 = time.perf_counter()
        path = self.out / "checkpoints" / f"{self.name}_{sim.step:08d}.h5"
        attrs = sim.attrs()
        if self.averager is not None:
            attrs.update(self.averager.attrs())
        hdf5.write_checkpoint(sim.comm, path, sim.ps, attrs)
        if sim.comm.is_root and self.opts.keep_checkpoints > 0:
            for old in hdf5.rotate_checkpoints(self.out / "checkpoints", sim.run_id,
                                               self.opts.keep_checkpoints):
                log.debug("removed checkpoint %s (keeping %d)", old, self.opts.keep_checkpoints)
        sim.timers["output"] += time.perf_counter() - t0
        return path

    def average(self):
        """One statistics sample (collective): a bulk.csv row; profile sums after the start."""
        sim = self.sim
        sim.refresh_pressure()
        self.bulk.row(self.averager.sample(sim.column_sums, sim.ps, sim.t))

    def write_statistics(self):
        sim = self.sim
        if self.averager is None or not sim.comm.is_root:
            return
        data, scalars = self.averager.profiles()
        profiles.write(self.out, data, scalars, {"time": sim.t, "case": self.name,
                                                 "parameters": sim.parameters_json()})

    def probe(self):
        sim = self.sim
        if not self.sampler.probes:
            return
        sim.refresh_pressure()
        self.probes.row([sim.t] + self.sampler.sample(sim.comm, sim.ps, sim.cells, sim.t,
                                                      sim.slab_axis))

    def done(self):
        o, s = self.opts, self.sim
        return s.t >= o.t_end - 1e-12 or bool(o.max_steps and s.step >= o.max_steps)

    def _balance_table(self, resumed):
        """balance.csv: every load-balance check (step, time, load before, slab faces after,
        in m), a row as it happens. A restart on another number of ranks widens the face
        columns to the larger count (rows of fewer ranks leave the rest empty)."""
        path = self.out / "balance.csv"
        faces = self.sim.comm.size + 1
        if resumed and self.sim.comm.is_root and path.exists():
            with open(path) as f:
                header = f.readline().strip().split(",")
            faces = max(faces, sum(1 for c in header if c.startswith("face")))
            widen_faces(path, faces)
        cols = ["step", "time [s]", "imbalance [-]"] + [f"face{k} [m]" for k in range(faces)]
        self.balance_faces = faces
        return Table(path, cols, self.sim.comm.is_root, append=resumed,
                     until=(0, self.sim.step) if resumed else None)

    def _write_balance(self):
        sim = self.sim
        ax = sim.slab_axis
        for step, t, load, faces in sim.balance_log[self.balance_written:]:
            metres = [float(sim.grid.origin[ax] + f * sim.grid.size[ax]) for f in faces]
            self.balance.row([step, t, load] + metres + [""] * (self.balance_faces - len(faces)))
        self.balance_written = len(sim.balance_log)

    def _log_startup_memory(self):
        """Per rank: rows generated and owned after the start-up's balance, and the peak
        memory of the start-up over the interpreter's (before the first evaluation loads the
        kernels), in bytes per owned row."""
        table = self.sim.comm.gather_rows([float(v) for v in self.sim.startup_memory])
        for rank, (generated, owned, base, peak) in enumerate(table):
            log.info("start-up memory of rank %d: %d rows generated, %d owned, peak %.0f MB over"
                     " %.0f MB before the particles (%.0f bytes per row)", rank, generated,
                     owned, (peak - base) / 1e6, base / 1e6, (peak - base) / max(owned, 1.0))

    def _on_signal(self, signum, frame):
        self.sim.stop_requested = True
        self.signal_name = signal.Signals(signum).name

    def run(self):
        sim = self.sim
        comm = sim.comm
        self._prepare_dirs()
        root = comm.is_root
        resumed = self.restart is not None
        if resumed:
            sim.restore(self.restart)
            log.info("%s: restarted from %s at t = %.6g s, step %d, on %d rank(s)", self.name,
                     self.restart, sim.t, sim.step, comm.size)
        else:
            sim.start()
            self._log_startup_memory()
        if not sim.run_id:  # a new run (or a checkpoint older than run ids)
            sim.run_id = comm.bcast(uuid.uuid4().hex if root else None)
        kept = None
        if root:
            if resumed:
                kept = self._clean_restart()
            else:
                self._clean_fresh()
        self.snapshots, self.next_snapshot = comm.bcast(kept) if resumed else ([], 0)
        self.last_snapshot_step = sim.step
        self._write_config()
        until = (0, sim.t) if resumed else None
        self.diag = Table(self.out / "diagnostics.csv", DIAGNOSTICS, root, append=resumed,
                          until=until)
        self.probes = Table(self.out / "probes.csv", ["time [s]"] + self.sampler.columns(), root,
                            append=resumed, until=until)
        self.balance = self._balance_table(resumed)
        self.bulk = None
        if self.averager is not None:
            if resumed:
                self.averager.restore(sim.restored_attrs)
            self.bulk = Table(self.out / "bulk.csv", BULK, root, append=resumed, until=until)
        if resumed and root:
            if self.snapshots:
                xdmf.write(self.out / f"{self.name}.xdmf", self.snapshots, self.fields)
            dropped = self.diag.dropped + self.probes.dropped + self.balance.dropped + (
                self.bulk.dropped if self.bulk is not None else 0)
            if dropped:
                log.info("dropped %d table row(s) written after t = %.6g s (written again now)",
                         dropped, sim.t)
        comm.barrier()
        self.wall0 = time.perf_counter()
        self.signal_name = None
        handlers = {s: signal.signal(s, self._on_signal) for s in (signal.SIGUSR1, signal.SIGTERM)}
        try:
            return self._loop(resumed)
        finally:
            for s, h in handlers.items():
                signal.signal(s, h)
            for table in (self.diag, self.probes, self.balance, self.bulk):
                if table is not None:
                    table.close()

    def _loop(self, resumed):
        sim, o, comm = self.sim, self.opts, self.sim.comm
        sim.timers = dict.fromkeys(sim.timers, 0.0)  # time the loop, not the JIT warm-up
        log.info("%s: %d particles on %d rank(s), dim %d, h = %.4g m, dt = %.3g s, "
                 "slabs along %s at cells %s", self.name, sim.n_global, comm.size, sim.phys.dim,
                 sim.phys.h, sim.dt, "xyz"[sim.slabs.axis], sim.slabs.faces.tolist())
        if not resumed:
            if self.averager is not None:
                self.averager.evaluated(sim.column_sums, sim.ps, sim.wall_acc, 0.0)
                self.average()
            self.snapshot()
            self.probe()
        step0 = sim.step
        inf = float("inf")
        next_out = next_on_grid(sim.t, o.output_every) if o.output_every > 0 else inf
        next_probe = next_on_grid(sim.t, o.probe_every) if o.probe_every > 0 else sim.t
        next_ckpt = next_on_grid(sim.t, o.checkpoint_every) if o.checkpoint_every > 0 else inf
        every = self.averager.spec.every if self.averager is not None else 0.0
        next_stat = next_on_grid(sim.t, every) if every > 0 else inf
        last_report = loop0 = time.perf_counter()
        last_step, last_t = sim.step, sim.t
        while not self.done() and not sim.stop_agreed:
            dt = sim.dt
            sim.advance()
            if self.averager is not None:
                self.averager.evaluated(sim.column_sums, sim.ps, sim.wall_acc, dt)
            if len(sim.balance_log) > self.balance_written:
                self._write_balance()
            if sim.t >= next_stat - 1e-12:
                self.average()
                next_stat = next_on_grid(sim.t, every)
            if sim.t >= next_probe - 1e-12:
                self.probe()
                next_probe = next_on_grid(sim.t, o.probe_every) if o.probe_every > 0 else sim.t
            if sim.t >= next_out - 1e-12 and not self.done():
                self.snapshot()
                next_out = next_on_grid(sim.t, o.output_every)
            if sim.t >= next_ckpt - 1e-12 and not self.done():
                self.checkpoint()
                next_ckpt = next_on_grid(sim.t, o.checkpoint_every)
            now = time.perf_counter()
            if now - last_report >= o.progress_every:
                log.info("%s", progress_line(sim.t, o.t_end, sim.step, sim.dt,
                                             sim.step - last_step, sim.t - last_t,
                                             now - last_report))
                last_report, last_step, last_t = now, sim.step, sim.t
        wall_loop = time.perf_counter() - loop0
        if self.last_snapshot_step != sim.step:
            self.snapshot()
        ckpt = self.checkpoint()
        steps = sim.step - step0
        rate = sim.n_global * steps / wall_loop if wall_loop > 0 else 0.0
        stopped = sim.stop_agreed and not self.done()
        if stopped:
            log.warning("stopped on a signal at t = %.6g s, step %d; checkpoint %s "
                        "(continue with --restart latest)", sim.t, sim.step, ckpt)
        log.info("done: t = %.5g s, %d steps in %.1f s wall (%.1f steps/s, %.3g particle-steps/s "
                 "on %d rank(s)); output in %s", sim.t, steps, wall_loop,
                 steps / wall_loop if wall_loop > 0 else 0.0, rate, comm.size, self.out)
        names = list(sim.timers)
        table = comm.gather_rows([sim.timers[k] for k in names])
        # the spread between ranks is the load imbalance: the fast rank waits in halo/integrate
        for rank, row in enumerate(table):
            log.info("phases (s) of rank %d: %s", rank,
                     ", ".join(f"{k} {v:.2f}" for k, v in zip(names, row)))
        return {"steps": steps, "wall": wall_loop, "particle_steps_per_s": rate,
                "checkpoint": ckpt, "stopped": stopped,
                "snapshots": [self.out / s[1] for s in self.snapshots]}
