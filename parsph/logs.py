"""Rank-aware logging: rank 0 logs INFO and up; other ranks only ERROR, tagged with the rank."""

import logging
import sys


def setup(rank, level=logging.INFO):
    handler = logging.StreamHandler(sys.stderr)
    tag = "" if rank == 0 else f"[rank {rank}] "
    handler.setFormatter(logging.Formatter(f"parsph {tag}%(levelname)s: %(message)s"))
    root = logging.getLogger("parsph")
    root.handlers[:] = [handler]
    root.setLevel(level if rank == 0 else logging.ERROR)
    root.propagate = False
