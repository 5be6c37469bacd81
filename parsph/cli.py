"""Command line of DESIGN.md §5.

    python -m parsph --list
    python -m parsph CASE --help
    python -m parsph CASE [--set NAME=VALUE ...] [--out DIR] [--t-end T] [--max-steps N]
                          [--output-every T] [--checkpoint-every T] [--probe-every T]
                          [--restart FILE|latest] [--fields a,b,...]

Exit status: 0 done; 2 bad input (nothing run or written); 3 the run failed; 4 stopped on
SIGUSR1/SIGTERM after writing a checkpoint (continue with --restart latest).
Every rank parses and validates the same arguments, so bad input stops all ranks at once;
an unexpected error on one rank aborts the whole job (MPI_Abort) instead of leaving the
others waiting in a collective.
"""

import argparse
import json
import logging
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


def parse(argv):
    """(case instance, RunOptions, output dir) from the command line, or raise ConfigError.
    Returns None for --list / --help (after printing)."""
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
    restart = None
    if args.restart:
        restart = _checkpoint_path(args.restart, out)
        params = _restart_params(cls, restart, overrides)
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
             "progress_every": args.progress_every, "slab_axis": args.slab_axis,
             "balance_every": args.balance_every, "balance_threshold": args.balance_threshold,
             "balance_cost": args.balance_cost}
    run = RunOptions(t_end=params.t_end, fields=fields,
                     output_every=_pick(args.output_every, cls.output_every),
                     probe_every=_pick(args.probe_every, cls.probe_every),
                     **{k: v for k, v in given.items() if v is not None})
    check(run)
    return "run", (cls(params), run, out, restart)


def _checkpoint_path(arg, out):
    """The checkpoint to restart from: a file, or 'latest' in the run's directory."""
    from .io.hdf5 import CheckpointError, check_checkpoint, latest_checkpoint
    try:
        if arg == "latest":
            path, skipped = latest_checkpoint(Path(out) / "checkpoints")
            for bad, why in skipped:
                log.warning("skipping checkpoint %s: %s", bad, why)
            return path
        check_checkpoint(arg)
        return Path(arg)
    except CheckpointError as e:
        raise ConfigError(f"--restart {arg}: {e}") from None


def _restart_params(cls, path, overrides):
    """The checkpoint's case parameters, with the command line's --set values on top."""
    from .io.hdf5 import load_attrs
    stored = json.loads(load_attrs(path)["parameters"])["case"]
    return resolve(cls.Params, overrides, base=stored)


def _pick(value, default):
    return default if value is None else value


def main(argv=None):
    comm = Comm()
    logs.setup(comm.rank)
    try:
        what, payload = parse(argv)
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
        from .simulation import RunFailed
        if isinstance(e, RunFailed):
            if comm.is_root:
                log.error("run failed: %s", e)
            return EXIT_FAILED
        log.error("run failed on rank %d: %s\n%s", comm.rank, e, traceback.format_exc())
        if comm.size > 1:
            comm.abort(EXIT_FAILED)
        return EXIT_FAILED


