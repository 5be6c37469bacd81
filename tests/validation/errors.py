"""Error norms of the validation tests."""

import numpy as np


def rel_l2(value, exact):
    """Relative L2 norm of value - exact."""
    return float(np.sqrt(np.sum((value - exact) ** 2) / np.sum(exact ** 2)))
