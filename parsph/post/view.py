"""A 3-D view of one output time, drawn by ParaView from the run's XDMF sidecar:

    python -m parsph.post view DIR [--time 0.6] [--png FILE] [--size 1600x900]

writes DIR/view_0.6s.png: the snapshot nearest the time asked for, fluid coloured by speed
|velocity| (m/s), walls translucent. The drawing is done by ParaView's pvbatch running
paraview_scene.py (it reads the XDMF with the Xdmf3 reader, as a ParaView user would).
Debian's pvbatch draws through GLX only (it aborts on "bad X server connection" without a
display, even with --force-offscreen-rendering), so without DISPLAY it draws on a private
Xvfb (a virtual X server on Mesa's software renderer; Debian package xvfb), started here with
-displayfd (it reports the display number once it accepts connections) and -noreset: an X
server resets when its last client leaves, and pvbatch, which connects more than once, then
failed now and then ("bad X server connection"), as it did under xvfb-run.
"""

import contextlib
import logging
import os
import select
import shutil
import subprocess
from pathlib import Path

import numpy as np

from ..io import load, xdmf

log = logging.getLogger(__name__)

SCENE = Path(__file__).with_name("paraview_scene.py")
SIZE = (1600, 900)  # pixels


class ViewUnavailable(RuntimeError):
    """ParaView's pvbatch, or a display to draw on, is missing."""


def check():
    """(pvbatch, Xvfb or None when a display is set); raise ViewUnavailable saying why not."""
    pvbatch = shutil.which("pvbatch")
    if pvbatch is None:
        raise ViewUnavailable("ParaView's pvbatch is not installed "
                              "(Debian: apt-get install paraview python3-paraview)")
    if os.environ.get("DISPLAY"):
        return pvbatch, None
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise ViewUnavailable("no display and no Xvfb for pvbatch to draw on "
                              "(Debian: apt-get install xvfb)")
    return pvbatch, xvfb


@contextlib.contextmanager
def display(xvfb, timeout=30.0):
    """The DISPLAY to draw on: $DISPLAY when xvfb is None, else a private Xvfb's."""
    if xvfb is None:
        yield os.environ["DISPLAY"]
        return
    rfd, wfd = os.pipe()
    server = subprocess.Popen([xvfb, "-displayfd", str(wfd), "-screen", "0", "1920x1080x24",
                               "-nolisten", "tcp", "-noreset"], pass_fds=(wfd,),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(wfd)
    try:
        number = b""
        while not number.endswith(b"\n"):
            ready, _, _ = select.select([rfd], [], [], timeout)
            chunk = os.read(rfd, 16) if ready else b""
            if not chunk:
                raise ViewUnavailable("Xvfb did not start")
            number += chunk
        yield f":{int(number)}"
    finally:
        os.close(rfd)
        server.terminate()
        server.wait(timeout=timeout)


def nearest(snapshots, time):
    """The (time, file, counts) of `snapshots` whose time is nearest `time` (s)."""
    if not snapshots:
        raise FileNotFoundError("no snapshot listed")
    return min(snapshots, key=lambda s: abs(s[0] - time))


def sphere_radius(snapshot):
    """Half the particle spacing (m): (mass / density)^(1/dim) / 2, median over particles."""
    d = load(snapshot)
    dim = int(d["attrs"].get("dim", 3))
    return 0.5 * float(np.median(d["mass"] / d["density"]) ** (1.0 / dim))


def render(out_dir, time=0.6, png=None, size=SIZE, timeout=600):
    """Draw DIR's snapshot nearest `time` (s) into `png` (default DIR/view_<time>s.png, the
    time asked for); returns (png path, time drawn in s)."""
    out_dir = Path(out_dir)
    found = sorted(out_dir.glob("*.xdmf"))
    if len(found) != 1:
        raise FileNotFoundError(f"{out_dir}: expected one XDMF file, found {len(found)}")
    t, rel, _ = nearest(xdmf.read(found[0]), time)
    png = Path(png) if png else out_dir / f"view_{time:g}s.png"
    title = f"{found[0].stem}   t = {t:.3f} s"
    pvbatch, xvfb = check()
    args = [pvbatch, "--no-mpi", str(SCENE), str(found[0].resolve()), repr(t),
            str(png.resolve()), str(size[0]), str(size[1]), repr(sphere_radius(out_dir / rel)),
            title]
    # pvbatch is an MPI program of its own: it must not take a launcher's variables for its
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_"))}
    log.info("drawing %s at t = %.6g s into %s", found[0], t, png)
    png.unlink(missing_ok=True)
    with display(xvfb) as screen:
        r = subprocess.run(args, capture_output=True, text=True, timeout=timeout,
                           env=dict(env, DISPLAY=screen))
    if r.returncode != 0 or not png.exists():
        raise RuntimeError(f"pvbatch failed ({r.returncode}): {r.stderr[-2000:]}")
    return png, t
