"""The hydrostatic density difference of Fourtakas' density diffusion against the exact
binomial series in rational arithmetic."""

from fractions import Fraction

import numpy as np

from parsph.physics.continuity import SERIES_LIMIT, hydrostatic_pair

RHO0, GAMMA, C0 = 1000.0, 7.0, 40.0
B = RHO0 * C0 ** 2 / GAMMA


def exact(e, gamma=7, terms=60):
    """rho0 ((1 + e)^(1/gamma) - 1) for a rational e, |e| < 0.1, to far below 1e-16."""
    k = Fraction(1, gamma)
    c, power, total = k, e, Fraction(0)
    for n in range(1, terms):
        total += c * power
        c = c * (k - n) / (n + 1)
        power *= e
    return float(RHO0 * total)


def test_within_round_off_of_the_exact_value():
    """Series and pow agree with the exact value, for both particles of a pair (e and -e): to
    1e-15 of it below SERIES_LIMIT (where pow(1 + e, 1/gamma) - 1 loses digits to
    cancellation), to 1e-13 above."""
    worst_series, worst_pow = 0.0, 0.0
    es = np.concatenate([np.linspace(-0.05, 0.05, 1001), [1e-9, -1e-9, 1e-6, -3e-4]])
    for e in es:
        gdotr = e * B / RHO0
        e_used = RHO0 * gdotr / B  # the value the function sees
        want = exact(Fraction(e_used))
        if want == 0.0:
            continue
        # this particle's side of the pair and the other's, from the same odd and even parts
        got, other = hydrostatic_pair(gdotr, RHO0, B, GAMMA)
        want_other = exact(Fraction(-e_used))
        err = max(abs(got - want) / abs(want), abs(other - want_other) / abs(want_other))
        if abs(e_used) < SERIES_LIMIT:
            worst_series = max(worst_series, err)
            pow_err = abs(RHO0 * ((1.0 + e_used) ** (1.0 / GAMMA) - 1.0) - want) / abs(want)
            worst_pow = max(worst_pow, pow_err)
        else:
            assert err < 1e-13, e
    print(f"worst relative error below |e| = {SERIES_LIMIT}: series {worst_series:.2e}, "
          f"pow - 1 {worst_pow:.2e}")
    assert worst_series < 1e-15
    assert worst_pow > 10 * worst_series


def test_below_the_vacuum_density():
    """A difference that the EOS cannot hold (1 + e <= 0) is -rho0, as before."""
    assert hydrostatic_pair(-2.0 * B / RHO0, RHO0, B, GAMMA)[0] == -RHO0
