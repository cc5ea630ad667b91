#!/usr/bin/python3
"""Off-screen RViz harness: Xvfb + RViz on a config, wait for the window, screenshot to PNG.

Used by the RViz rostests and usable by hand:

    test/rviz_harness.py --config rviz/demo.rviz --out .ws/shot.png [--expect 255,0,255] [--timeout 40]

API (import with sys.path pointing at this folder):
    shot = capture(config, out_png, expect=[(r, g, b), ...], timeout=40.0)
    shot.histogram      # {(r, g, b): pixel count}
    count_colour(shot.histogram, (r, g, b))  # pixels of that colour, any shading
    count_saturated(shot.histogram)          # pixels that are clearly coloured (not grey)

capture() waits on conditions, never a fixed delay: first for the RViz main window to map,
then it takes screenshots until every `expect` colour is present and at least `min_coloured`
pixels are clearly coloured (or the timeout passes), and it
fails unless RViz is still alive and the frame is not blank. OGRE sometimes crashes during
start-up on Mesa's llvmpipe (about 1 start in 50), so a start that dies or stays black is
retried, up to `retries` starts in all.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

RGB = Tuple[int, int, int]
SCREEN = "1280x800x24"
# The 3-D view inside the RViz window on that screen when the config hides the panels
# (`Panels: []`, as the configs in rviz/ do): menu and tool bar above, status bar below.
# Colours are judged only in here, so icons and text of the Qt chrome never count.
RENDER_CROP = "1240x700+18+66"


class RvizHarnessError(RuntimeError):
    pass


@dataclass
class Screenshot:
    path: str
    histogram: Dict[RGB, int] = field(default_factory=dict)
    attempts: int = 1
    missing: List[RGB] = field(default_factory=list)  # expected colours not found at the end


def _free_display() -> int:
    for n in range(90, 200):
        if not os.path.exists(f"/tmp/.X{n}-lock") and not os.path.exists(f"/tmp/.X11-unix/X{n}"):
            return n
    raise RvizHarnessError("no free X display number in :90..:199")


def _wait(predicate, timeout: float, period: float = 0.2) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return predicate()


def histogram(png: str, crop: Optional[str] = RENDER_CROP) -> Dict[RGB, int]:
    """Colour histogram of a PNG (of its `crop` region, WxH+X+Y) via ImageMagick: {(r, g, b): count}."""
    cmd = ["convert", png] + (["-crop", crop, "+repage"] if crop else [])
    cmd += ["-alpha", "off", "-depth", "8", "-format", "%c", "histogram:info:-"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    hist: Dict[RGB, int] = {}
    for m in re.finditer(r"^\s*(\d+):\s*\(\s*(\d+),\s*(\d+),\s*(\d+)", out, re.M):
        rgb = (int(m.group(2)), int(m.group(3)), int(m.group(4)))
        hist[rgb] = hist.get(rgb, 0) + int(m.group(1))
    return hist


def count_colour(hist: Dict[RGB, int], rgb: Sequence[int], tol: int = 30, min_shade: float = 0.35) -> int:
    """Pixels that show `rgb` under RViz lighting: p ~ k * rgb with k in [min_shade, 1.15]."""
    c = [float(x) for x in rgb]
    cc = sum(x * x for x in c) or 1.0
    total = 0
    for p, n in hist.items():
        k = sum(a * b for a, b in zip(p, c)) / cc
        if min_shade <= k <= 1.15 and max(abs(a - k * b) for a, b in zip(p, c)) <= tol:
            total += n
    return total


def count_saturated(hist: Dict[RGB, int], min_saturation: float = 0.4, min_value: int = 60) -> int:
    """Pixels that are clearly coloured (RViz's background and grid are grey)."""
    total = 0
    for (r, g, b), n in hist.items():
        hi, lo = max(r, g, b), min(r, g, b)
        if hi >= min_value and (hi - lo) / hi >= min_saturation:
            total += n
    return total


def _window_up(display: str, config: str) -> bool:
    """The main window is up once a window is titled '<config file> - RViz' (not the splash)."""
    r = subprocess.run(["xwininfo", "-root", "-tree", "-display", display], capture_output=True, text=True)
    return r.returncode == 0 and f"{os.path.basename(config)} - RViz" in r.stdout


def _screenshot(display: str, out_png: str) -> None:
    subprocess.run(["import", "-display", display, "-window", "root", out_png], check=True,
                   capture_output=True, timeout=20)


def _stop(proc: Optional[subprocess.Popen]) -> None:
    if proc is None or proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=5)
    except (subprocess.TimeoutExpired, ProcessLookupError):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()


def _one_start(config: str, out_png: str, expect: Sequence[RGB], min_coloured: int, timeout: float,
               log_dir: str, attempt: int) -> Screenshot:
    display_num = _free_display()
    display = f":{display_num}"
    xvfb = rviz = None
    xlog = open(os.path.join(log_dir, f"xvfb_{attempt}.log"), "w")
    rlog = open(os.path.join(log_dir, f"rviz_{attempt}.log"), "w")
    try:
        xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", SCREEN, "-nolisten", "tcp"],
                                stdout=xlog, stderr=xlog, start_new_session=True)
        if not _wait(lambda: os.path.exists(f"/tmp/.X11-unix/X{display_num}") or xvfb.poll() is not None, 10):
            raise RvizHarnessError("Xvfb did not come up")
        if xvfb.poll() is not None:
            raise RvizHarnessError(f"Xvfb exited with {xvfb.returncode}")
        env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1")
        rviz = subprocess.Popen(["rviz", "-d", config, "--splash-screen", ""], stdout=rlog, stderr=rlog, env=env, start_new_session=True)
        if not _wait(lambda: rviz.poll() is not None or _window_up(display, config), timeout):
            raise RvizHarnessError(f"RViz window did not appear within {timeout:.0f} s")
        if rviz.poll() is not None:
            raise RvizHarnessError(f"RViz exited during start-up with {rviz.returncode}")
        shot = Screenshot(out_png, attempts=attempt)

        def expected_visible() -> bool:
            if rviz.poll() is not None:
                return True  # stop waiting; judged below
            _screenshot(display, out_png)
            shot.histogram = histogram(out_png)
            shot.missing = [c for c in expect if count_colour(shot.histogram, c) < 50]
            blank = len(shot.histogram) < 8
            return not blank and not shot.missing and count_saturated(shot.histogram) >= min_coloured

        _wait(expected_visible, timeout, period=0.5)
        if rviz.poll() is not None:
            raise RvizHarnessError(f"RViz died while rendering (exit {rviz.returncode})")
        if len(shot.histogram) < 8:
            raise RvizHarnessError("the frame is blank")
        return shot
    finally:
        _stop(rviz)
        _stop(xvfb)
        xlog.close()
        rlog.close()


def capture(config: str, out_png: str, expect: Sequence[RGB] = (), timeout: float = 40.0,
            retries: int = 3, min_coloured: int = 0) -> Screenshot:
    """Screenshot of RViz on `config` into `out_png`; see the module doc."""
    for tool in ("Xvfb", "rviz", "import", "convert", "xwininfo"):
        if shutil.which(tool) is None:
            raise RvizHarnessError(f"'{tool}' is not installed (make deps)")
    os.makedirs(os.path.dirname(os.path.abspath(out_png)), exist_ok=True)
    log_dir = tempfile.mkdtemp(prefix="rviz_harness_")
    errors = []
    for attempt in range(1, retries + 1):
        try:
            return _one_start(config, out_png, expect, min_coloured, timeout, log_dir, attempt)
        except RvizHarnessError as e:
            errors.append(f"start {attempt}: {e}")
    raise RvizHarnessError("; ".join(errors) + f" (logs in {log_dir})")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--expect", action="append", default=[], help="r,g,b colour that must appear")
    ap.add_argument("--timeout", type=float, default=40.0)
    args = ap.parse_args()
    expect = [tuple(int(v) for v in e.split(",")) for e in args.expect]
    shot = capture(args.config, args.out, expect, args.timeout)
    print(f"{shot.path}: {len(shot.histogram)} colours, {count_saturated(shot.histogram)} coloured pixels,"
          f" attempts {shot.attempts}, missing {shot.missing}")
    return 1 if shot.missing else 0


if __name__ == "__main__":
    sys.exit(main())
