"""The pair-stress diagnostic (parsph.post.pair_stress) on a lattice in a linear shear
u = gamma z, periodic along x and y: the viscous pair term carries rho nu gamma across a
plane (to the lattice sums' accuracy: 0.86 of it at h = 1.3 dx, 0.98 at 2.5 dx) and a uniform
pressure carries nothing."""

import numpy as np

from parsph.geometry import lattice
from parsph.kernels import NAMES, sigma
from parsph.post.pair_stress import plane_forces


def test_linear_shear_stress_across_a_plane():
    dx, gamma, nu, rho0 = 0.01, 2.0, 1e-3, 1000.0
    h = 2.5 * dx  # the lattice sums approach the integrals as h / dx grows
    lx = ly = 0.12
    x = lattice((0.0, 0.0, 0.0), (lx, ly, 0.16), dx, 3).x
    n = len(x)
    v = np.zeros_like(x)
    v[:, 0] = gamma * x[:, 2]
    kern = NAMES["wendland"]
    fp, fv = plane_forces(x, v, np.full(n, 500.0), np.full(n, rho0), np.full(n, rho0 * dx ** 3),
                          np.full(n, nu), 0.08, lx, ly, h, kern, sigma(kern, 3, h))
    exact = -rho0 * nu * gamma  # the fluid below holds back the faster fluid above
    print(f"viscous {fv / (lx * ly):.5f} Pa against {exact:.5f}, pressure {fp / (lx * ly):.2e} Pa")
    assert abs(fv / (lx * ly) / exact - 1) < 0.03
    assert abs(fp / (lx * ly)) < 1e-9


def test_sliding_lattice_layers_feel_a_tangential_pressure_force():
    """The mechanism behind the channel's plug (docs/validation/channel.md): a uniform
    pressure p0 over a lattice whose upper half is shifted along x by a fraction s of a
    spacing. The pair pressure term then pushes the upper half along x with a force
    proportional to p0 (zero for s = 0 and s = 1/2, where the layers sit symmetrically), so
    the still water's pressure, a thousand times the bed stress, is what matters."""
    dx, rho0 = 0.01, 1000.0
    h = 1.3 * dx
    lx = ly = 0.12
    kern = NAMES["wendland"]
    x0 = lattice((0.0, 0.0, 0.0), (lx, ly, 0.16), dx, 3).x
    n = len(x0)
    force = {}
    for shift in (0.0, 0.25, 0.5):
        for p0 in (1000.0, 2000.0):
            x = x0.copy()
            x[x[:, 2] > 0.08, 0] += shift * dx
            fp, _ = plane_forces(x, np.zeros_like(x), np.full(n, p0), np.full(n, rho0),
                                 np.full(n, rho0 * dx ** 3), np.zeros(n), 0.08, lx, ly, h,
                                 kern, sigma(kern, 3, h))
            force[shift, p0] = fp / (lx * ly)
    print("tangential pressure stress (Pa) by shift and pressure:",
          {k: f"{v:.3e}" for k, v in force.items()})
    assert abs(force[0.0, 1000.0]) < 1e-9 and abs(force[0.5, 1000.0]) < 1e-9
    assert abs(force[0.25, 1000.0]) > 1.0  # against a bed stress of about 1 Pa
    assert abs(force[0.25, 2000.0] / force[0.25, 1000.0] - 2.0) < 1e-9


def test_pressure_split_into_layer_means_and_fluctuations():
    """On the quarter-shifted lattice: a pressure that depends on z only is all in the
    layer means' part; random fluctuations about it carry nothing (every row of a layer has
    the same neighbourhood, and the fluctuations sum to zero over a layer), so a
    fluctuation part in a run is a correlation of p' with the particles' arrangement; the
    parts add up to the whole (the term is linear in p)."""
    from parsph.post.pair_stress import layer_means
    dx, rho0 = 0.01, 1000.0
    h = 1.3 * dx
    lx = ly = 0.12
    kern = NAMES["wendland"]
    x = lattice((0.0, 0.0, 0.0), (lx, ly, 0.16), dx, 3).x
    x[x[:, 2] > 0.08, 0] += 0.25 * dx
    n = len(x)
    args = (np.full(n, rho0), np.full(n, rho0 * dx ** 3), np.zeros(n), 0.08, lx, ly, h, kern,
            sigma(kern, 3, h))
    zero = np.zeros_like(x)

    def stress(p):
        return plane_forces(x, zero, p, *args)[0] / (lx * ly)

    hydro = 1000.0 - 9810.0 * x[:, 2]
    assert np.allclose(layer_means(x[:, 2], hydro, dx), hydro, rtol=0, atol=1e-9)
    noise = np.random.default_rng(1).normal(0.0, 20.0, n)
    p = hydro + noise
    mean = layer_means(x[:, 2], p, dx)
    whole, means, fluct = stress(p), stress(mean), stress(p - mean)
    print(f"pressure stress {whole:.4f} Pa = layer means {means:.4f} + fluctuations {fluct:.4f}")
    assert abs(whole - means - fluct) < 1e-9 * max(1.0, abs(whole))
    assert abs(means - stress(hydro)) < 0.05 * abs(stress(hydro))
    assert abs(fluct) < 1e-9
    assert abs(np.std(p - mean) / 20.0 - 1.0) < 0.05


def test_shear_factor_of_the_arrangement():
    """What the viscous term passes on of rho nu du/dz (shear_factor): 0.86 on the cubic
    lattice at h = 1.3 dx (its fourth moments anisotropic at that support: for a normal
    strain the same sums give 1.05), within 2 % of 1 at h = 2.5 dx, and near 1 on the
    lattice jittered by 0.3 dx (the channel's own arrangements read 0.86-0.96,
    docs/validation/channel.md)."""
    from parsph.post.pair_stress import shear_factor
    dx, rho0 = 0.01, 1000.0
    lx = ly = 0.12
    kern = NAMES["wendland"]
    x0 = lattice((0.0, 0.0, 0.0), (lx, ly, 0.12), dx, 3).x
    n = len(x0)
    rho, m = np.full(n, rho0), np.full(n, rho0 * dx ** 3)

    def factor(x, h_over_dx):
        h = h_over_dx * dx
        return shear_factor(x, rho, m, 0.06, lx, ly, h, kern, sigma(kern, 3, h), rho0)

    jitter = x0 + np.random.default_rng(3).uniform(-0.3, 0.3, x0.shape) * dx
    jitter[:, :2] %= lx
    f13, f25, fj = factor(x0, 1.3), factor(x0, 2.5), factor(jitter, 1.3)
    print(f"shear factor: lattice h = 1.3 dx {f13:.4f}, 2.5 dx {f25:.4f}; jittered 0.3 dx "
          f"at 1.3 dx {fj:.4f}")
    assert abs(f13 - 0.8625) < 0.002
    assert abs(f25 - 1.0) < 0.02
    assert 0.93 < fj < 1.03
