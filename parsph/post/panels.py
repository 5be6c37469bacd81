"""A row of time-series panels for a run and the runs compared with it (pair_stress,
coherence): the figure, its axes, and the runs with their colours."""

from pathlib import Path

COLOURS = tuple(f"C{i}" for i in range(10))  # matplotlib's default cycle


def check_compared(runs):
    """ValueError unless every run compared ({label: dir}) and the run itself get a colour of
    their own."""
    if len(runs) > len(COLOURS) - 1:
        raise ValueError(f"at most {len(COLOURS) - 1} runs to compare with, not {len(runs)}")


def row_of_panels(out_dir, runs, count):
    """(pyplot, figure, axes, [(label, dir, colour)]): `count` panels side by side sharing
    their y axis; DIR first under its folder's name, then `runs` ({label: dir})."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    check_compared(runs or {})
    out_dir = Path(out_dir)
    dirs = {out_dir.name: out_dir}
    dirs.update({label: Path(d) for label, d in (runs or {}).items()})
    fig, axes = plt.subplots(1, count, figsize=(5 * count, 4), sharey=True)
    return plt, fig, axes, [(label, d, c) for (label, d), c in zip(dirs.items(), COLOURS)]


def finish(plt, fig, axes, ylabel, path):
    """Time axes, the y label, the legend in the last panel; the figure written to `path`
    (PNG) and closed. Returns path."""
    for ax in axes:
        ax.set_xlabel("time [s]")
    axes[0].set_ylabel(ylabel)
    axes[-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
