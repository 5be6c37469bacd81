"""SPHERIC Test 2 (3-D dam break) against the MARIN experiment: figures and figures of merit.

    python -m parsph.post dam_break DIR [--data FILE]

Writes DIR/heights.png (H1..H4), DIR/pressures.png (P1..P8), DIR/side_view.png (fluid near
y = 0.5 coloured by |u| at a few times, where the snapshots are kept), DIR/metrics.json and
DIR/figures_of_merit.md (a table of every run given, e.g. the spacings of a convergence
study), for the simulation and the experiment where it has the figure:

- front arrival at H3 and H2 (first time above 0.01, 0.02 and 0.05 m) and first water at H1;
- RMS height error at H1..H4 over 0..2 s; the return wave at H2 (first crossing of 0.25 m
  after 1 s);
- P1..P4 peaks in 0.3..1 s, raw and after a 10 ms moving average, and for P1 and P3 the
  peak of the pressure averaged over the sensor's face patch (P1_area, P3_area);
- P5..P8 (box top) 10 ms extremes in 0.3..0.7 s, of the Shepard value and of the sensor
  reading, which is the Shepard value where the point is wet and 0 (the atmosphere) where
  it is dry: wet when the fluid fills at least half of the kernel volume that the wall
  leaves free (fluid fraction >= 0.5 (1 - solid fraction)), as a thin film that covers the
  sensor does, while one or two splash particles at the edge of the support do not;
- the run-up on the far wall (x = 0) from the snapshots: the height of the 10th highest
  fluid particle within 0.1 m of the wall (spray above it ignored), and how many fluid
  particles stand above z = 1 m there;
- the density excursion of the fluid from the snapshots: the largest |rho / rho0 - 1| of any
  particle, its 99.9th percentile and how many particles are above 5 % (the largest is one
  particle's and moves by several per cent with the last bits of a run; the percentile
  and the count are the steadier figures for comparing runs);
- the fluid that went through a wall, from the snapshots: how many fluid particles are
  inside the tank's walls or the box (the case's solid_depth > 0), how many of them are past
  the first layer of wall particles (deeper than dx / 2), the deepest in spacings, and how
  many are beyond the walls' layers, where no wall particle holds them;
- the issue 11 targets, each with its margin.

Gauge names: H1 x = 0.496 (behind the box), H2 0.992, H3 1.488 (nearest the door), H4
2.638 (reservoir), as DESIGN.md section 4, AQUAgpusph and Lethe name them; the data file's
header has H1 and H3 swapped (its first H column is x = 1.488), which `experiment` undoes.
"""

import dataclasses
import functools
import json
from pathlib import Path

import numpy as np

from .. import case as case_mod
from ..case import CASES_DIR
from ..config import from_dict
from ..io import load

DATA = CASES_DIR / "data" / "spheric_test2_exp.dat"
GAUGES = ("H1", "H2", "H3", "H4")
SENSORS = tuple(f"P{k}" for k in range(1, 9))
# the data file's H columns in order, by the names used here
FILE_GAUGES = ("H3", "H2", "H1", "H4")
ARRIVAL = 0.01  # m: the height that marks the front's arrival at a gauge
THRESHOLDS = (0.01, 0.02, 0.05)  # m: arrival thresholds reported at H3 and H2
RETURN_LEVEL = 0.25  # m: the return wave at H2 is its first crossing after RETURN_AFTER
RETURN_AFTER = 1.0  # s
SMOOTH = 0.01  # s: moving-average window for the filtered pressure peak
TOP_WINDOW = (0.3, 0.7)  # s: where the box-top sensors are compared
RUNUP_REACH = 0.1  # m: fluid this close to the far wall counts for its run-up
RUNUP_RANK = 10  # the run-up is the height of this highest particle there
RUNUP_HIGH = 1.0  # m: particles above this at the far wall are counted
DENSITY_HIGH = 0.05  # |rho / rho0 - 1| above which fluid particles are counted
DENSITY_PERCENTILE = 99.9
TARGETS = {"H2_rms_m": 0.03, "return_H2_s": 0.1, "P1_smoothed_rel": 0.25, "H3_arrival_s": 0.03}


def experiment(path=DATA):
    d = np.loadtxt(path, skiprows=1)
    cols = ("t",) + SENSORS + FILE_GAUGES
    return {name: d[:, k] for k, name in enumerate(cols)}


def simulation(out_dir):
    d = np.genfromtxt(Path(out_dir) / "probes.csv", delimiter=",", names=True)
    res = {"t": d["time_s"]}
    for g in GAUGES:
        res[g] = d[f"{g}_m"]
    for p in SENSORS:
        res[p] = d[f"{p}_p_Pa"]
        res[p + "_fraction"] = d[f"{p}_fraction_"]
        res[p + "_solid"] = d[f"{p}_solid_"]
    for p in ("P1", "P3"):
        res[p + "_area"] = d[f"{p}_area_p_Pa"]
    return res


def sensor_reading(sim, name):
    """The Shepard pressure where the sensor is wet, 0 where it is dry (module docstring)."""
    wet = sim[name + "_fraction"] >= 0.5 * (1.0 - sim[name + "_solid"])
    return np.where(wet, np.nan_to_num(sim[name]), 0.0)


def arrival(t, h, level=ARRIVAL, after=0.0):
    """First time after `after` that the height exceeds `level` (s), None if never."""
    wet = np.flatnonzero((h > level) & (t >= after))
    return float(t[wet[0]]) if len(wet) else None


def peak(t, p, lo=0.3, hi=1.0):
    m = (t >= lo) & (t <= hi)
    if not m.any():
        return None, None
    p = np.nan_to_num(p[m], nan=-np.inf)
    k = int(np.argmax(p))
    return float(p[k]), float(t[m][k])


def smooth(t, p, window=SMOOTH):
    """Centred moving average of p over `window` seconds (uniform sampling assumed)."""
    dt = float(np.median(np.diff(t))) if len(t) > 1 else window
    n = max(1, int(round(window / dt)))
    if n == 1:
        return p
    kernel = np.ones(n) / n
    return np.convolve(np.nan_to_num(p), kernel, mode="same")


def extremes(t, p, window=TOP_WINDOW):
    """(min, max) of the 10 ms average of p in `window` (Pa), None if the run ends before."""
    m = (t >= window[0]) & (t <= window[1])
    if not m.any():
        return None, None
    s = smooth(t, p)[m]
    return float(s.min()), float(s.max())


def _runup_row(d):
    """[t, run-up height (m), particles above RUNUP_HIGH] of one snapshot."""
    x = d["position"]
    near = (d["kind"] == 0) & (x[:, 0] < RUNUP_REACH)
    z = np.sort(x[near, 2])[::-1]
    height = float(z[RUNUP_RANK - 1]) if len(z) >= RUNUP_RANK else 0.0
    return [float(d["attrs"]["time"]), height, int(np.count_nonzero(z > RUNUP_HIGH))]


def _density_row(d):
    """[t, largest |rho/rho0 - 1|, its 99.9th percentile, particles above 5 %] of the fluid of
    one snapshot (None without densities or fluid)."""
    if "density" not in d:
        return None
    rho0 = float(d["attrs"]["parameters"]["physics"]["rho0"])
    e = np.abs(d["density"][d["kind"] == 0] / rho0 - 1.0)
    if not len(e):
        return None
    return [float(d["attrs"]["time"]), float(e.max()),
            float(np.percentile(e, DENSITY_PERCENTILE)), int(np.count_nonzero(e > DENSITY_HIGH))]


def snapshot_case(d):
    """The case of a snapshot with the parameters it ran with (a parameter the code no
    longer has is left out); made once for all the snapshots of a run."""
    return _case(d["attrs"]["case"], json.dumps(d["attrs"]["parameters"]["case"], sort_keys=True))


@functools.lru_cache(maxsize=8)
def _case(name, parameters):
    """The case `name` with its parameters given as JSON (the snapshot's)."""
    cls = case_mod.load(name)
    stored = json.loads(parameters)
    known = {f.name for f in dataclasses.fields(cls.Params)}
    return cls(from_dict(cls.Params, {k: v for k, v in stored.items() if k in known}))


def _walls_row(d):
    """[t, fluid particles inside the walls or the box, those past the first layer of wall
    particles (deeper than dx / 2), the deepest (in dx), those beyond the walls' outer faces
    (deeper than their layers)] of one snapshot (None where the case has no solid_depth). A
    particle just inside a face is one that came a little closer to the walls than the
    spacing; past the first layer it went through it."""
    case = snapshot_case(d)
    fluid = d["kind"] == 0
    depth = case.solid_depth(d["position"][fluid])
    if depth is None:
        return None
    dx = float(case.p.dx)
    inside = depth[depth > 0.0] / dx
    return [float(d["attrs"]["time"]), int(len(inside)), int(np.count_nonzero(inside > 0.5)),
            float(inside.max()) if len(inside) else 0.0,
            int(np.count_nonzero(inside > case.layers()))]


# per-snapshot tables: file, header, the row of a snapshot, the column types
RUNUP = ("runup.csv", "time [s],runup [m],above_1m [-]", _runup_row, (float, float, int))
DENSITY = ("density.csv", "time [s],max_excursion [-],p99.9_excursion [-],above_5pct [-]",
           _density_row, (float, float, float, int))
WALLS = ("walls.csv", "time [s],inside [-],past_first_layer [-],deepest [dx],beyond_layers [-]",
         _walls_row, (float, int, int, float, int))


def snapshot_tables(out_dir, tables=(RUNUP, DENSITY, WALLS)):
    """The rows of each table over the snapshots (each snapshot read once), written to
    DIR/<file> and read from it where the snapshots are gone (the runs of the validation
    page keep their tables, not their particles)."""
    out_dir = Path(out_dir)
    found = [[] for _ in tables]
    for path in sorted((out_dir / "snapshots").glob("*.h5")):
        d = load(path)
        for rows, (_, _, row_of, _) in zip(found, tables):
            row = row_of(d)
            if row is not None:
                rows.append(row)
    for rows, (name, header, _, types) in zip(found, tables):
        table = out_dir / name
        if rows:
            with open(table, "w") as f:
                f.write(header + "\n")
                f.writelines(",".join(repr(v) for v in row) + "\n" for row in rows)
        elif table.exists():
            d = np.atleast_2d(np.loadtxt(table, delimiter=",", skiprows=1))
            rows.extend([kind(v) for kind, v in zip(types, r)] for r in d)
    return found


def metrics(sim, exp, t_max=2.0, out_dir=None):
    out = {"t_end": float(sim["t"][-1])}
    upto = min(t_max, sim["t"][-1])
    m = exp["t"] <= upto
    for g in GAUGES:
        hs = np.interp(exp["t"][m], sim["t"], sim[g])
        out[g] = {"rms_error_m": float(np.sqrt(np.mean((hs - exp[g][m]) ** 2))),
                  "rms_window_s": [0.0, float(upto)]}
    for g in ("H3", "H2"):
        for level in THRESHOLDS:
            out[g][f"arrival_{level:g}m"] = {"sim": arrival(sim["t"], sim[g], level),
                                             "exp": arrival(exp["t"], exp[g], level)}
    out["H1"]["first_water"] = {"sim": arrival(sim["t"], sim["H1"]),
                                "exp": arrival(exp["t"], exp["H1"])}
    out["H2"]["return"] = {"sim": arrival(sim["t"], sim["H2"], RETURN_LEVEL, RETURN_AFTER),
                           "exp": arrival(exp["t"], exp["H2"], RETURN_LEVEL, RETURN_AFTER),
                           "level_m": RETURN_LEVEL, "after_s": RETURN_AFTER}
    for p in SENSORS[:4]:
        ps, ts = peak(sim["t"], sim[p])
        pf, tf = peak(sim["t"], smooth(sim["t"], sim[p]))
        pe, te = peak(exp["t"], exp[p])
        pef, tef = peak(exp["t"], smooth(exp["t"], exp[p]))
        out[p] = {"peak_sim_Pa": ps, "time_sim_s": ts, "peak_exp_Pa": pe, "time_exp_s": te,
                  "peak_sim_smoothed_Pa": pf, "time_sim_smoothed_s": tf,
                  "peak_exp_smoothed_Pa": pef, "time_exp_smoothed_s": tef}
        if p + "_area" in sim:
            pa, ta = peak(sim["t"], sim[p + "_area"])
            paf, taf = peak(sim["t"], smooth(sim["t"], sim[p + "_area"]))
            out[p].update({"peak_sim_area_Pa": pa, "time_sim_area_s": ta,
                           "peak_sim_area_smoothed_Pa": paf, "time_sim_area_smoothed_s": taf})
    for p in SENSORS[4:]:
        lo, hi = extremes(sim["t"], sim[p])
        rlo, rhi = extremes(sim["t"], sensor_reading(sim, p))
        elo, ehi = extremes(exp["t"], exp[p])
        out[p] = {"window_s": list(TOP_WINDOW), "shepard_smoothed_min_Pa": lo,
                  "shepard_smoothed_max_Pa": hi, "reading_smoothed_min_Pa": rlo,
                  "reading_smoothed_max_Pa": rhi, "exp_smoothed_min_Pa": elo,
                  "exp_smoothed_max_Pa": ehi}
    if out_dir is not None:
        rows, dens, walls = snapshot_tables(out_dir)
        if rows:
            k = int(np.argmax([r[1] for r in rows]))
            high = [r[0] for r in rows if r[2] > 0]
            out["far_wall"] = {"runup_max_m": rows[k][1], "runup_time_s": rows[k][0],
                               "above_1m_max": max(r[2] for r in rows),
                               "above_1m_first_last_s": [high[0], high[-1]] if high else None,
                               "series": rows}
        if dens:
            k = int(np.argmax([r[1] for r in dens]))
            out["density"] = {"max_excursion": dens[k][1], "max_time_s": dens[k][0],
                              "p99_9_excursion_max": max(r[2] for r in dens),
                              "above_5pct_max": max(r[3] for r in dens), "series": dens}
        if walls:
            k = int(np.argmax([r[1] for r in walls]))
            out["walls"] = {"inside_max": walls[k][1], "inside_max_time_s": walls[k][0],
                            "past_first_layer_max": max(r[2] for r in walls),
                            "deepest_dx": max(r[3] for r in walls),
                            "beyond_layers_max": max(r[4] for r in walls), "series": walls}
    out["targets"] = targets(out)
    return out


def targets(m):
    """The issue 11 targets at the finest spacing, each as (value, bound, met)."""
    res = {}

    def diff(entry):
        if entry["sim"] is None or entry["exp"] is None:
            return None
        return entry["sim"] - entry["exp"]

    checks = {
        "H2_rms_m": m["H2"]["rms_error_m"],
        "return_H2_s": diff(m["H2"]["return"]),
        "P1_smoothed_rel": (None if m["P1"]["peak_sim_smoothed_Pa"] is None else
                            m["P1"]["peak_sim_smoothed_Pa"] / m["P1"]["peak_exp_smoothed_Pa"] - 1),
        "H3_arrival_s": diff(m["H3"]["arrival_0.01m"]),
    }
    for name, value in checks.items():
        bound = TARGETS[name]
        res[name] = {"value": value, "bound": bound,
                     "met": None if value is None else bool(abs(value) <= bound)}
    return res


def _fmt(value, digits=3):
    if isinstance(value, int):  # a count
        return str(value)
    return "-" if value is None else f"{value:.{digits}f}"


def kpa(value):
    return None if value is None else value / 1e3


def table(result):
    """The figures of merit of every run side by side (markdown), the experiment's last."""
    labels = list(result)
    first = result[labels[0]]
    rows = [("steps", None)]
    rows += [(f"RMS height error {g} (m)", lambda m, g=g: (m[g]["rms_error_m"], None))
             for g in GAUGES]
    for g in ("H3", "H2"):
        rows += [(f"{g} arrival, {lv:g} m (s)",
                  lambda m, g=g, lv=lv: (m[g][f"arrival_{lv:g}m"]["sim"],
                                         m[g][f"arrival_{lv:g}m"]["exp"]))
                 for lv in THRESHOLDS]
    rows += [("H1 first water (s)", lambda m: (m["H1"]["first_water"]["sim"],
                                               m["H1"]["first_water"]["exp"])),
             ("H2 return, 0.25 m after 1 s (s)", lambda m: (m["H2"]["return"]["sim"],
                                                             m["H2"]["return"]["exp"]))]
    for p in ("P1", "P3"):
        rows += [(f"{p} peak raw (kPa)", lambda m, p=p: (kpa(m[p]["peak_sim_Pa"]),
                                                          kpa(m[p]["peak_exp_Pa"]))),
                 (f"{p} peak 10 ms (kPa)",
                  lambda m, p=p: (kpa(m[p]["peak_sim_smoothed_Pa"]),
                                  kpa(m[p]["peak_exp_smoothed_Pa"]))),
                 (f"{p} peak over the face, 10 ms (kPa)",
                  lambda m, p=p: (kpa(m[p].get("peak_sim_area_smoothed_Pa")), None))]
    rows += [(f"{p} reading, 10 ms min in 0.3..0.7 s (kPa)",
              lambda m, p=p: (kpa(m[p]["reading_smoothed_min_Pa"]),
                              kpa(m[p]["exp_smoothed_min_Pa"]))) for p in SENSORS[4:]]
    rows += [("far-wall run-up (m)",
              lambda m: (m["far_wall"]["runup_max_m"] if "far_wall" in m else None, None))]
    rows += [(name, lambda m, key=key, scale=scale: (
        m["density"][key] * scale if "density" in m else None, None))
        for name, key, scale in (
            ("largest abs(rho/rho0 - 1), one particle (%)", "max_excursion", 100.0),
            ("abs(rho/rho0 - 1), 99.9th percentile, largest (%)", "p99_9_excursion_max", 100.0),
            ("particles above 5 %, most in a snapshot", "above_5pct_max", 1))]
    rows += [(name, lambda m, key=key: (m["walls"][key] if "walls" in m else None, None))
             for name, key in (("fluid inside the walls and the box, most in a snapshot",
                                "inside_max"),
                               ("past the walls' first layer (0.5 dx), most",
                                "past_first_layer_max"),
                               ("the deepest of them (dx)", "deepest_dx"),
                               ("beyond the walls' layers, most in a snapshot",
                                "beyond_layers_max"))]
    lines = ["| figure | " + " | ".join(labels) + " | experiment |",
             "|---|" + "---|" * (len(labels) + 1)]
    for name, get in rows:
        if get is None:
            cells = [str(result[k].get("steps", "-")) for k in labels] + ["-"]
        else:
            cells = [_fmt(get(result[k])[0]) for k in labels] + [_fmt(get(first)[1])]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append("| targets met (H2 RMS, return, P1 10 ms, H3 arrival) | " + " | ".join(
        " ".join("yes" if t["met"] else "no" if t["met"] is not None else "-"
                 for t in result[k]["targets"].values()) for k in labels) + " | |")
    return "\n".join(lines) + "\n"


def figures(out_dir, data=DATA, runs=None, t_max=None, t_min=0.0):
    """Figures and metrics of one run directory; `runs` adds more (label -> dir) to the plots;
    `t_min`, `t_max` (s) narrow the time axes of the plots. Pressures are drawn raw (thin)
    (thin: the Shepard value) and as the sensor reads them after the 10 ms moving average
    (thick: 0 where the sensor is dry)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    exp = experiment(data)
    runs = dict(runs or {})
    runs.setdefault(out_dir.name, out_dir)
    sims = {label: simulation(d) for label, d in runs.items()}
    t_end = max(s["t"][-1] for s in sims.values())
    if t_max is not None:
        t_end = min(t_end, t_max)

    def shown(t):
        return (t >= t_min) & (t <= t_end)

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, g in zip(axes.flat, GAUGES):
        m = shown(exp["t"])
        ax.plot(exp["t"][m], exp[g][m], "k", lw=1, label="experiment (MARIN)")
        for label, s in sims.items():
            k = shown(s["t"])
            ax.plot(s["t"][k], s[g][k], lw=1, label=label)
        ax.set_title(g)
        ax.set_ylabel("water height [m]")
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "heights.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(4, 2, figsize=(10, 11), sharex=True)
    for ax, p in zip(axes.T.flat, SENSORS):
        m = shown(exp["t"])
        ax.plot(exp["t"][m], exp[p][m] / 1e3, "k", lw=1.0, label="experiment (MARIN)")
        for label, s in sims.items():
            k = shown(s["t"])
            raw = ax.plot(s["t"][k], s[p][k] / 1e3, lw=0.5, alpha=0.4)[0]
            reading = smooth(s["t"], sensor_reading(s, p))
            ax.plot(s["t"][k], reading[k] / 1e3, lw=1.3, color=raw.get_color(),
                    label=f"{label} (reading, 10 ms average)")
        ax.set_title(p)
        ax.set_ylabel("pressure [kPa]")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "pressures.png", dpi=110)
    plt.close(fig)

    side_view(out_dir)
    result = {label: metrics(s, exp, out_dir=runs[label]) for label, s in sims.items()}
    for label, d in runs.items():
        result[label]["steps"] = steps(d)
    (out_dir / "metrics.json").write_text(json.dumps(result, indent=2) + "\n")
    (out_dir / "figures_of_merit.md").write_text(table(result))
    return result


def steps(out_dir):
    """The last step of a run's diagnostics.csv (None without one)."""
    path = Path(out_dir) / "diagnostics.csv"
    if not path.exists():
        return None
    d = np.genfromtxt(path, delimiter=",", names=True)
    return int(np.atleast_1d(d["step"])[-1])


def side_view(out_dir, times=(0.2, 0.4, 0.6, 1.0)):
    """Fluid particles within 0.1 m of y = 0.5, at the snapshots nearest `times`."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    snaps = sorted((out_dir / "snapshots").glob("*.h5"))
    if not snaps:
        return None
    stamps = []
    for p in snaps:
        stamps.append(float(load_time(p)))
    fig, axes = plt.subplots(len(times), 1, figsize=(9, 2.2 * len(times)), sharex=True)
    for ax, t in zip(np.atleast_1d(axes), times):
        k = int(np.argmin(np.abs(np.array(stamps) - t)))
        d = load(snaps[k])
        fluid = (d["kind"] == 0) & (np.abs(d["position"][:, 1] - 0.5) < 0.1)
        walls = (d["kind"] == 1) & (np.abs(d["position"][:, 1] - 0.5) < 0.1)
        x = d["position"]
        speed = np.linalg.norm(d["velocity"][fluid], axis=1)
        ax.scatter(x[walls, 0], x[walls, 2], s=1, c="0.6")
        sc = ax.scatter(x[fluid, 0], x[fluid, 2], s=2, c=speed, cmap="viridis", vmin=0, vmax=4)
        ax.set_aspect("equal")
        ax.set_ylim(-0.1, 1.0)
        ax.set_title(f"t = {stamps[k]:.2f} s", fontsize=9)
    fig.colorbar(sc, ax=axes, label="|u| [m/s]", shrink=0.8)
    np.atleast_1d(axes)[-1].set_xlabel("x [m]")
    fig.savefig(out_dir / "side_view.png", dpi=110)
    plt.close(fig)
    return out_dir / "side_view.png"


def load_time(path):
    import h5py
    with h5py.File(path, "r") as f:
        return f.attrs["time"]
