"""Slab faces and load imbalance over time, from DIR/balance.csv."""

from pathlib import Path

import numpy as np


def figure(out_dir, png=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    data = np.genfromtxt(out_dir / "balance.csv", delimiter=",", names=True)
    faces = [n for n in data.dtype.names if n.startswith("face")]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True,
                                   gridspec_kw={"height_ratios": [3, 1]})
    t = data["time_s"]
    for k, name in enumerate(faces):
        ax1.step(t, data[name], where="post", color="k" if k in (0, len(faces) - 1) else "C0")
    for r in range(len(faces) - 1):
        ax1.fill_between(t, data[faces[r]], data[faces[r + 1]], step="post", alpha=0.15,
                         color=f"C{r}", label=f"rank {r}")
    ax1.set_ylabel("slab faces along the slab axis [m]")
    ax1.legend(loc="upper right", fontsize=8)
    ax2.plot(t, data["imbalance_"], ".", ms=3)
    ax2.axhline(1.05, color="r", lw=0.8, ls="--")
    ax2.set_ylabel("max/mean load")
    ax2.set_xlabel("time [s]")
    fig.tight_layout()
    png = Path(png) if png else out_dir / "balance.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png
