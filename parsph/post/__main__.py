"""Figures from output directories:

    python -m parsph.post balance DIR      slab faces and load over time -> DIR/balance.png
    python -m parsph.post dam_break DIR    SPHERIC Test 2 against the experiment -> DIR/*.png
    python -m parsph.post dam_break_2d DIR the 2-D collapse's front against Martin & Moyce
                                           -> DIR/front.png, metrics.json
    python -m parsph.post channel DIR      channel profiles against the log law, Nezu &
                                           Nakagawa and DNS -> DIR/*.png, metrics.json
    python -m parsph.post pair_stress DIR  channel: the shear stress that the pressure and
                                           viscous pair terms carry -> DIR/pair_stress.csv,
                                           pair_stress.png [--compare LABEL=DIR]
    python -m parsph.post coherence DIR    channel: how much of the velocity fluctuation is
                                           resolved flow and how much particle noise ->
                                           DIR/coherence.csv, coherence.png [--since T]
                                           [--t-max T] [--patch N] [--compare LABEL=DIR]
    python -m parsph.post rolls DIR        channel: the start-up rolls' amplitude over time ->
                                           DIR/rolls.csv, rolls.png [--compare LABEL=DIR]
    python -m parsph.post view DIR         3-D view (ParaView) at --time -> DIR/view_<time>s.png
"""

import argparse
import json
import math
import sys

from . import balance, channel, coherence, dam_break, dam_break_2d, pair_stress, rolls, view
from .panels import check_compared


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m parsph.post", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what",
                    choices=("balance", "channel", "coherence", "dam_break", "dam_break_2d",
                             "pair_stress", "rolls", "view"))
    ap.add_argument("dir")
    ap.add_argument("--png", help="balance, coherence, pair_stress, rolls, view: the figure's "
                    "file (default DIR/balance.png, coherence.png, pair_stress.png, rolls.png, "
                    "view_<time>s.png)")
    ap.add_argument("--time", type=float, default=0.6,
                    help="view: draw the snapshot nearest this time (s; default 0.6)")
    ap.add_argument("--size", default="1600x900", help="view: image size WxH in pixels")
    ap.add_argument("--data", default=str(dam_break.DATA), help="dam_break: measured series")
    ap.add_argument("--compare", action="append", default=[], metavar="LABEL=DIR",
                    help="dam_break, dam_break_2d, channel, pair_stress, coherence, rolls: "
                    "another run to draw in the same figures")
    ap.add_argument("--t-min", type=float, default=0.0, help="dam_break: start of the time axes (s)")
    ap.add_argument("--since", type=float, default=0.0,
                    help="coherence: the snapshots from this time on (s)")
    ap.add_argument("--patch", type=int, default=4,
                    help="coherence: patch side in spacings (default 4; other sizes go to "
                    "DIR/coherence_pN.csv)")
    ap.add_argument("--t-max", type=float, help="dam_break: end of the time axes; coherence: "
                    "the snapshots up to this time (s)")
    args = ap.parse_args(argv)
    runs = dict(item.split("=", 1) for item in args.compare)
    if args.what in ("coherence", "pair_stress", "rolls"):
        try:
            check_compared(runs)  # before the tables: those figures are drawn last
        except ValueError as e:
            ap.error(f"--compare for {args.what}: {e}")
    if args.what == "balance":
        sys.stdout.write(f"wrote {balance.figure(args.dir, args.png)}\n")
        return 0
    if args.what == "channel":
        result = channel.figures(args.dir)
        sys.stdout.write(json.dumps(result, indent=2) + "\n")
        sys.stdout.write(f"wrote {args.dir}/profiles.png, history.png, slices.png, metrics.json\n")
        if runs:
            channel.compare(args.dir, runs)
            sys.stdout.write(f"wrote {args.dir}/compare.png, figures_of_merit.md\n")
        return 0
    if args.what == "coherence":
        try:
            until = math.inf if args.t_max is None else args.t_max
            rows = coherence.table(args.dir, args.since, args.patch, until)
        except FileNotFoundError as e:
            sys.stderr.write(f"python -m parsph.post coherence: {e}\n")
            return 2
        for (band, name), (rms, f) in coherence.summary(rows).items():
            size = (f"-u'w' {rms:.3f} u_tau^2" if name == "uw" else f"{name}' {rms:.3f} u_tau")
            sys.stdout.write(f"z/H {band}: {size}, coherent fraction {f:.2f}\n")
        per = len(coherence.BANDS) * len(coherence.COMPONENTS)
        png = coherence.figure(args.dir, runs, args.since, args.patch, until, args.png)
        sys.stdout.write(f"{len(rows) // per} snapshot(s); wrote {args.dir}/"
                         f"{coherence.csv_name(args.patch)}, {png}\n")
        return 0
    if args.what == "pair_stress":
        for row in pair_stress.table(args.dir):
            t, frac, pressure, viscous, balance_pa, resolved = row[:6]
            split = (f" (layer means {row[6]:+.3f}, fluctuations {row[7]:+.3f}, p' rms "
                     f"{row[8]:.1f} Pa)" if len(row) > 6 else "")
            factor = (f", the viscous term's shear factor {row[9]:.3f}" if len(row) > 9
                      else "")
            sys.stdout.write(f"t = {t:7.3f} s  z/H = {frac:.2f}: pressure {pressure:+.3f} Pa"
                             f"{split}, viscous {viscous:+.3f} Pa, resolved -rho u'w' "
                             f"{resolved:+.3f} Pa; balance -{balance_pa:.3f} Pa{factor}\n")
        sys.stdout.write(f"wrote {args.dir}/pair_stress.csv, "
                         f"{pair_stress.figure(args.dir, runs, args.png)}\n")
        return 0
    if args.what == "rolls":
        try:
            rows = rolls.table(args.dir)
            png = rolls.figure(args.dir, runs, args.png)
        except FileNotFoundError as e:
            sys.stderr.write(f"python -m parsph.post rolls: {e}\n")
            return 2
        for t, aw, av, fw, fv, free_w, free_v, drift in rows:
            sys.stdout.write(f"t = {t:7.3f} s: w {aw:+.3f} u_tau ({fw:+.3f} of the start's; "
                             f"{free_w:.3f} at any phase, drift {drift:+.3f} wavelengths), "
                             f"v {av:+.3f} u_tau ({fv:+.3f}; {free_v:.3f})\n")
        sys.stdout.write(f"wrote {args.dir}/rolls.csv, {png}\n")
        return 0
    if args.what == "view":
        width, height = (int(v) for v in args.size.lower().split("x"))
        try:
            png, t = view.render(args.dir, args.time, args.png, (width, height))
        except view.ViewUnavailable as e:
            sys.stderr.write(f"python -m parsph.post view: {e}\n")
            return 3
        sys.stdout.write(f"wrote {png} (t = {t:.6g} s)\n")
        return 0
    if args.what == "dam_break_2d":
        result = dam_break_2d.figures(args.dir, runs or None)
        sys.stdout.write(json.dumps(result, indent=2) + "\n")
        sys.stdout.write(f"wrote {args.dir}/front.png, metrics.json, figures_of_merit.md\n")
        return 0
    result = dam_break.figures(args.dir, args.data, runs or None, t_max=args.t_max,
                               t_min=args.t_min)
    sys.stdout.write(json.dumps(result, indent=2) + "\n")
    sys.stdout.write(f"wrote {args.dir}/heights.png, pressures.png, side_view.png, metrics.json\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
