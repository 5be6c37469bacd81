"""The Case base class that the files in cases/ fill in, and how a case is found by name.

A case file holds a docstring (physics, reference, run command, cost), a parameters
dataclass (fields made with parsph.config.param; every case has `dx` and `t_end`), and one
Case subclass that turns the parameters into a Physics model, a Domain, the initial
particles (numpy) and its probes. No MPI, no loop, no logging set-up.
"""

import ast
import importlib.util
import inspect
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .config import ConfigError

CASES_DIR = Path(__file__).resolve().parent.parent / "cases"


@dataclass
class Domain:
    """Box holding every particle (m). Along a periodic axis [lo, hi) is the period; along
    other axes a particle outside [lo, hi] has left the domain: with `outflow` a fluid
    particle that leaves is removed (counted and logged, as DualSPHysics excludes it),
    else the run fails. `slab_axis` (0, 1, 2): the axis cut into slabs across ranks when the
    run's slab_axis is "auto" (None: the longest)."""

    lo: tuple
    hi: tuple
    periodic: tuple = (False, False, False)
    outflow: bool = False
    slab_axis: int = None


@dataclass
class Initial:
    """Initial particles of a region: global ids (unique, the same whatever the region),
    positions (n, 3), velocities (n, 3), densities, masses, kinds (FLUID / WALL) and the
    wetted wall area of each wall particle (m^2, m in 2-D; parsph.geometry.areas; None: no
    wall has any, and the wall function then has no stress to give)."""

    id: np.ndarray
    x: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    area: np.ndarray = None

    def __post_init__(self):
        n = len(self.x)
        if self.area is None:
            self.area = np.zeros(n)
        for name in ("id", "v", "rho", "mass", "kind", "area"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"initial {name} has {len(getattr(self, name))} rows, x has {n}")


class Case:
    """Base class: subclasses set `Params` and implement physics, domain and particles."""

    Params = None
    #: default snapshot and probe intervals (s) when the command line gives none
    output_every = 0.0
    probe_every = 0.0

    def __init__(self, params):
        self.p = params

    @property
    def name(self):
        return type(self).case_name

    def physics(self):
        raise NotImplementedError

    def domain(self):
        raise NotImplementedError

    def particles(self, region=None):
        """Initial particles inside `region` (pass it on to the parsph.geometry generators);
        None means all of them."""
        raise NotImplementedError

    def probes(self):
        """Probes sampled every probe_every seconds into probes.csv (parsph.probes)."""
        return []

    def statistics(self):
        """Plane-and-time averages the run accumulates (parsph.statistics.PlaneAverages),
        or None."""
        return None

    def solid_depth(self, x):
        """How deep (m) the points x (n, 3) are inside the case's solid walls, measured from
        the face the fluid sees (<= 0 outside them), or None where the case does not say:
        fluid particles at depth > 0 went through a wall (parsph.post reports them)."""
        return None


def case_files():
    return sorted(p for p in CASES_DIR.glob("*.py") if not p.name.startswith("_"))


def summary(path):
    """First line of a case file's docstring, without importing it."""
    doc = ast.get_docstring(ast.parse(Path(path).read_text())) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def load(name_or_path):
    """The Case subclass of a case given by name (a file in cases/) or by path."""
    path = Path(name_or_path)
    if not path.suffix == ".py":
        path = CASES_DIR / f"{name_or_path}.py"
    if not path.is_file():
        names = ", ".join(p.stem for p in case_files())
        raise ConfigError(f"unknown case {name_or_path!r}; the cases are: {names}")
    spec = importlib.util.spec_from_file_location(f"parsph_case_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    found = [obj for obj in vars(module).values()
             if inspect.isclass(obj) and issubclass(obj, Case) and obj is not Case
             and obj.__module__ == module.__name__]
    if len(found) != 1:
        raise ConfigError(f"case file {path} must define exactly one Case subclass")
    cls = found[0]
    cls.case_name = path.stem
    cls.doc = inspect.getdoc(module) or ""
    return cls
