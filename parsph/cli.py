"""Command line of DESIGN.md §5.

    python -m parsph --list
    python -m parsph CASE --help
    python -m parsph CASE [--set NAME=VALUE ...] [--out DIR] [--t-end T] [--max-steps N]
                          [--output-every T] [--checkpoint-every T] [--keep-checkpoints N]
                          [--probe-every T] [--restart FILE|latest] [--fields a,b,...]

Exit status: 0 done; 2 bad input (nothing run or written); 3 the run failed; 4 stopped on
SIGUSR1/SIGTERM after writing a checkpoint (continue with --restart latest).
Every rank parses and validates the same arguments, so bad input stops all ranks at once;
an unexpected error on one rank, or a file it cannot write, aborts the whole job
(MPI_Abort, exit 3) instead of leaving the others waiting in a collective.
"""

import argparse
import json
import logging
import signal
import sys
import traceback
from pathlib import Path

from . import case as case_mod
from . import logs
from .config import ConfigError, RunOptions, check, describe, resolve
from .parallel.comm import Comm

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
EXIT_SIGNAL = 4

log = logging.getLogger("parsph")


def _list_cases():
    rows = [(p.stem, case_mod.summary(p)) for p in case_mod.case_files()]
    width = max(len(r[0]) for r in rows) if rows else 0
    return "\n".join(f"{name:<{width}}  {text}" for name, text in rows)


def _case_help(cls):
    lines = [cls.doc.strip(), "", "parameters (--set NAME=VALUE):"]
    rows = describe(cls.Params)
    w = max(len(r[0]) for r in rows)
    for name, default, unit, allowed, text in rows:
        lines.append(f"  {name:<{w}}  default {default!s:<10} [{unit}]  {allowed:<24} {text}")
    return "\n".join(lines)


def _parser(cls=None):
    epilog = _case_help(cls) if cls else None
    p = argparse.ArgumentParser(prog="python -m parsph", epilog=epilog,
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                description="Weakly compressible SPH with LES, parallel over MPI.")
    p.add_argument("case", nargs="?", help="a case name (python -m parsph --list) or a case file")
    p.add_argument("--list", action="store_true", help="list the cases")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set a case parameter (see CASE --help)")
    p.add_argument("--out", help="output directory (default output/CASE)")
    p.add_argument("--t-end", type=float, help="simulated end time (s); the case's t_end")
    p.add_argument("--max-steps", type=int, help="stop after this global step")
    p.add_argument("--output-every", type=float, help="snapshot interval (s)")
    p.add_argument("--checkpoint-every", type=float, help="checkpoint interval (s)")
    p.add_argument("--keep-checkpoints", type=int, metavar="N",
                   help="keep the N newest checkpoints of the run (default 3; 0: keep all)")
    p.add_argument("--probe-every", type=float, help="probe sampling interval (s)")
    p.add_argument("--progress-every", type=float, help="wall seconds between progress lines")
    p.add_argument("--slab-axis", choices=("auto", "x", "y", "z"),
                   help="axis cut into slabs across ranks (default: the longest)")
    p.add_argument("--balance-every", type=int, help="load-balance check interval (steps)")
    p.add_argument("--balance-threshold", type=float, help="rebalance above this max/mean load")
    p.add_argument("--balance-cost", choices=("particles", "work"), help="load measure")
    p.add_argument("--restart", metavar="FILE|latest",
                   help="continue from a checkpoint (latest: the newest good one in --out)")
    p.add_argument("--fields", help="snapshot datasets, comma separated (default all)")
    return p


def parse(argv, comm):
    """("run", (case instance, RunOptions, output dir, checkpoint or None)) from the command
    line, or ("list" | "help", text); raises ConfigError on bad input."""
    argv = list(sys.argv[1:] if argv is None else argv)
    pre = _parser()
    pre_args, _ = pre.parse_known_args([a for a in argv if a not in ("-h", "--help")])
    if pre_args.list:
        return "list", _list_cases()
    if not pre_args.case:
        return "help", pre.format_help()
    cls = case_mod.load(pre_args.case)
    if "-h" in argv or "--help" in argv:
        return "help", _parser(cls).format_help()
    args = _parser(cls).parse_args(argv)
    overrides = {}
    for item in args.set:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected NAME=VALUE")
        name, value = item.split("=", 1)
        overrides[name.strip()] = value.strip()
    if args.t_end is not None:
        overrides["t_end"] = repr(args.t_end)
    out = args.out or f"output/{cls.case_name}"
    restart, params = None, None
    if args.restart:
        restart, stored = _choose_checkpoint(comm, args.restart, out)
        params = resolve(cls.Params, overrides, base=stored)
    else:
        params = resolve(cls.Params, overrides)
    fields = _pick(args.fields, "all")
    if fields != "all":
        from .io.hdf5 import SNAPSHOT
        bad = sorted(set(fields.split(",")) - set(SNAPSHOT))
        if bad:
            raise ConfigError(f"--fields: unknown field {bad[0]!r}; the fields are: "
                              + ", ".join(SNAPSHOT))
    given = {"max_steps": args.max_steps, "checkpoint_every": args.checkpoint_every,
             "keep_checkpoints": args.keep_checkpoints,
             "progress_every": args.progress_every, "slab_axis": args.slab_axis,
             "balance_every": args.balance_every, "balance_threshold": args.balance_threshold,
             "balance_cost": args.balance_cost}
    run = RunOptions(t_end=params.t_end, fields=fields,
                     output_every=_pick(args.output_every, cls.output_every),
                     probe_every=_pick(args.probe_every, cls.probe_every),
                     **{k: v for k, v in given.items() if v is not None})
    check(run)
    return "run", (cls(params), run, out, restart)


def _choose_checkpoint(comm, arg, out):
    """(checkpoint path, its case parameters) to restart from: a file, or 'latest', the
    newest complete checkpoint of the run last started in `out` (its run id is in
    out/config.json). One rank opens the files and tells the others, so that a start on P
    ranks opens each checkpoint once, not P times."""
    found = None
    if comm.is_root:
        found = _checkpoint_on_root(arg, out)
    path, stored, error, skipped = comm.bcast(found)
    if comm.is_root:
        for bad, why in skipped:
            log.warning("skipping checkpoint %s: %s", bad, why)
    if error:
        raise ConfigError(f"--restart {arg}: {error}")
    return Path(path), stored


def _checkpoint_on_root(arg, out):
    from .io.hdf5 import CheckpointError, check_checkpoint, latest_checkpoint
    try:
        skipped = []
        if arg == "latest":
            path, skipped = latest_checkpoint(Path(out) / "checkpoints", _run_id(out))
        else:
            path = Path(arg)
        attrs = check_checkpoint(path)
        stored = json.loads(attrs["parameters"])["case"]
        return str(path), stored, None, [(str(p), why) for p, why in skipped]
    except CheckpointError as e:
        return None, None, str(e), []


def _run_id(out):
    """The id of the run last started in directory `out` (None if it has none)."""
    try:
        return json.loads((Path(out) / "config.json").read_text()).get("run_id")
    except (OSError, ValueError):
        return None


def _pick(value, default):
    return default if value is None else value


def main(argv=None):
    comm = Comm()
    logs.setup(comm.rank)
    # past a file-size limit a write then fails with EFBIG, reported like a full disk,
    # instead of the signal killing this rank alone
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    try:
        what, payload = parse(argv, comm)
        if what in ("list", "help"):
            if comm.is_root:
                sys.stdout.write(payload + "\n")
            return EXIT_OK
        case, run, out, restart = payload
        from .io.hdf5 import require_mpi
        from .runner import Runner
        from .simulation import Simulation
        require_mpi()
        sim = Simulation(case, run, comm, out)
        result = Runner(sim, out, restart).run()
        return EXIT_SIGNAL if result["stopped"] else EXIT_OK
    except ConfigError as e:
        if comm.is_root:
            log.error("bad input: %s", e)
        return EXIT_BAD_INPUT
    except SystemExit as e:  # argparse: usage errors are bad input
        return EXIT_BAD_INPUT if e.code else EXIT_OK
    except Exception as e:
        from .io.errors import OutputError
        from .simulation import RunFailed
        if isinstance(e, RunFailed):  # raised on every rank at once
            if comm.is_root:
                log.error("run failed: %s", e)
            return EXIT_FAILED
        if isinstance(e, OutputError):  # this rank alone: the others wait in a collective
            log.error("run failed on rank %d: %s", comm.rank, e)
        else:
            log.error("run failed on rank %d: %s\n%s", comm.rank, e, traceback.format_exc())
        if comm.size > 1:
            comm.abort(EXIT_FAILED)
        return EXIT_FAILED


