"""Error norms of the validation tests, and the module of a case file (its exact
solutions and reference data)."""

import importlib.util

import numpy as np

from parsph.case import CASES_DIR


def case_module(name):
    """The module of cases/NAME.py, for the functions and data it defines beside its Case."""
    spec = importlib.util.spec_from_file_location(f"case_{name}", CASES_DIR / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def rel_l2(value, exact):
    """Relative L2 norm of value - exact."""
    return float(np.sqrt(np.sum((value - exact) ** 2) / np.sum(exact ** 2)))
