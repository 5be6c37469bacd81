"""2-D dam break: the surge front in Martin & Moyce's units, against their measurements."""

import numpy as np
from errors import case_module


def test_surge_front(run_case, tmp_path):
    snap, res = run_case("dam_break_2d", t_end=0.6)
    data = np.genfromtxt(tmp_path / "dam_break_2d" / "probes.csv", delimiter=",", names=True)
    mod = case_module("dam_break_2d")
    T, Z = data["T_"], data["Z_"]
    assert np.all(np.diff(T) > 0)
    print("   T    Z(exp)  Z(SPH)  ratio")
    ratios = []
    for t, z in mod.MARTIN_MOYCE:
        if t > T[-1]:
            continue
        zs = float(np.interp(t, T, Z))
        ratios.append(zs / z)
        print(f"{t:5.2f}  {z:6.2f}  {zs:6.3f}  {zs / z:5.3f}")
        # never faster than the shallow-water (Ritter) front Z = 1 + 2 T
        assert zs <= 1 + 2 * t
    late = [r for (t, _), r in zip(mod.MARTIN_MOYCE, ratios) if t >= 1.0]
    print(f"front ahead of the experiment by {100 * (np.mean(late) - 1):.1f} % on average for T >= 1")
    assert all(0.95 <= r <= 1.25 for r in late)
    assert np.all(np.diff(Z[T > 0.3]) >= -1e-9)  # the front only advances
