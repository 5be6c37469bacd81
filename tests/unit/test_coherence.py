"""The coherent fraction of a velocity field (parsph.post.coherence): white noise on a
disordered lattice reads 0, a field smooth over the patches 1, a mix their variances'
share, and a mean shear across a layer is not counted as fluctuation."""

import numpy as np

from parsph.geometry import lattice
from parsph.post.coherence import coherent_fraction

DX, L = 0.005, 0.16


def positions(seed):
    x = lattice((0.0, 0.0, 0.0), (L, L, 0.04), DX, 3).x
    return x + np.random.default_rng(seed).uniform(-0.3 * DX, 0.3 * DX, x.shape)


def test_noise_smooth_and_mixed_fields():
    x = positions(0)
    rng = np.random.default_rng(1)
    noise = rng.normal(0.0, 1.0, len(x))
    smooth = np.sin(2 * np.pi * x[:, 0] / L) * np.cos(2 * np.pi * x[:, 1] / L)
    smooth /= smooth.std()
    shear = 50.0 * x[:, 2]  # a mean profile: varies across every layer, not within a plane
    f = {name: coherent_fraction(x, q, DX, 4, L, L)[1] for name, q in
         (("noise", noise + shear), ("smooth", smooth + shear),
          ("mixed", smooth + noise + shear))}
    print({k: round(v, 3) for k, v in f.items()})
    assert abs(f["noise"]) < 0.03
    # a patch of 4 spacings averages a wave of 32 by sinc(pi / 8) along each axis: 0.90
    assert f["smooth"] > 0.85
    assert abs(f["mixed"] - 0.5 * f["smooth"]) < 0.05
    rms = coherent_fraction(x, noise + shear, DX, 4, L, L)[0]
    assert abs(rms - 1.0) < 0.05
    # a stress carried by noise correlated particle by particle, and by a smooth field
    w_noise = -0.5 * noise + rng.normal(0.0, 1.0, len(x))
    cov, f_noise = coherent_fraction(x, noise + shear, DX, 4, L, L, other=w_noise)
    assert abs(cov + 0.5) < 0.05 and abs(f_noise) < 0.05
    assert coherent_fraction(x, smooth, DX, 4, L, L, other=-smooth)[1] > 0.85


def test_table_of_a_run_and_from_its_csv(tmp_path):
    """The table of a short channel run's snapshots, and the same rows again from
    DIR/coherence.csv once the snapshots are gone."""
    import shutil

    from parsph import api
    from parsph.post import coherence
    out = tmp_path / "ch"
    # rolls of wavelength Ly / 2 = 24 spacings across, modulated over Lx = 24 along the
    # stream: smooth over 4-spacing patches (sinc(pi / 6) = 0.95 along each)
    api.run("channel", out, max_steps=6, output_every=0.0005, dx=0.1 / 12, lx=2.0, ly=4.0,
            perturbation=1.0, stats_start=0.0)
    rows = coherence.table(out)
    assert len(rows) >= 24 and len(rows) % 12 == 0
    assert {r[3] for r in rows} == {"u", "v", "w", "uw"}
    start = [r for r in rows if r[0] == 0.0 and r[3] == "w"]
    # the start-up rolls are smooth: at t = 0 the vertical velocity is all coherent
    print("coherent fraction of w at t = 0 by band:", [round(r[5], 3) for r in start])
    assert min(r[5] for r in start) > 0.8
    fine = coherence.table(out, patch=2)
    assert (out / "coherence_p2.csv").exists() and len(fine) == len(rows)
    # smaller patches average less of the rolls away: sinc(pi / 12)^4 = 0.955 (0.97 read)
    assert min(r[5] for r in fine if r[0] == 0.0 and r[3] == "w") > 0.94
    later = coherence.table(out, since=rows[-1][0])
    assert len(later) == 12 and later == rows[-12:]
    # a window [since, until]: the first snapshot only
    first = coherence.table(out, since=0.0, until=0.0)
    assert len(first) == 12 and first == rows[:12]
    shutil.rmtree(out / "snapshots")
    # the table kept every snapshot, whatever `since` the last call asked for
    again = coherence.table(out)
    assert [r[:4] for r in again] == [r[:4] for r in rows]
    assert np.allclose([r[4:] for r in again], [r[4:] for r in rows], rtol=1e-15, equal_nan=True)


def test_a_mean_profile_on_a_lattice_has_no_fluctuation():
    """Layers of one height each (a lattice, as a run starts): a profile u(z) leaves nothing
    (the round-off of the layer's heights is not taken for a trend)."""
    x = lattice((0.0, 0.0, 0.0), (L, L, 0.04), DX, 3).x
    rms, _ = coherent_fraction(x, 0.5 + 3.0 * np.log(x[:, 2] / DX + 1.0), DX, 4, L, L)
    assert rms < 1e-12
