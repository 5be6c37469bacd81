"""Kernels: normalisation, derivative against finite differences, compact support."""

import math

import numpy as np
import pytest

from parsph.kernels import CUBIC, WENDLAND, dw, sigma, w

KERNELS = [("wendland", WENDLAND), ("cubic", CUBIC)]


@pytest.mark.parametrize("name,kind", KERNELS)
@pytest.mark.parametrize("dim", [2, 3])
def test_normalisation(name, kind, dim):
    h = 0.7
    s = sigma(kind, dim, h)
    r = np.linspace(0.0, 2.0 * h, 200001)
    f = np.array([w(x, h, kind, s) for x in r])
    shell = 2.0 * math.pi * r if dim == 2 else 4.0 * math.pi * r ** 2
    integral = np.trapezoid(f * shell, r)
    print(f"{name} {dim}-D: integral of W = {integral:.9f}")
    assert abs(integral - 1.0) < 1e-6


@pytest.mark.parametrize("name,kind", KERNELS)
@pytest.mark.parametrize("dim", [2, 3])
def test_derivative_matches_finite_differences(name, kind, dim):
    h = 1.3
    s = sigma(kind, dim, h)
    eps = 1e-6
    worst = 0.0
    for r in np.linspace(0.01, 2.0 * h - 0.01, 97):
        fd = (w(r + eps, h, kind, s) - w(r - eps, h, kind, s)) / (2 * eps)
        worst = max(worst, abs(fd - dw(r, h, kind, s)))
    scale = abs(dw(0.6 * h, h, kind, s))
    print(f"{name} {dim}-D: max |dW/dr - FD| = {worst:.3e} (scale {scale:.3e})")
    assert worst < 1e-6 * scale
    assert dw(0.5 * h, h, kind, s) < 0.0


@pytest.mark.parametrize("name,kind", KERNELS)
def test_compact_support(name, kind):
    h = 0.5
    s = sigma(kind, 3, h)
    for r in (2.0 * h, 2.0 * h + 1e-12, 3.0 * h, 10.0):
        assert w(r, h, kind, s) == 0.0
        assert dw(r, h, kind, s) == 0.0
    assert w(2.0 * h * (1 - 1e-9), h, kind, s) >= 0.0
    assert w(0.0, h, kind, s) > w(h, h, kind, s) > 0.0
