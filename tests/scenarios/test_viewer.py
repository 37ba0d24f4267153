"""A run's recording.rrd opened in Rerun's web viewer in headless Chromium (Playwright).

Slow (the wasm viewer needs ~20-60 s on 2 cores before it draws the plots; the test polls the page until
the recording's timeline is loaded and the plots show their lines, :func:`plotted_pixels`):
``pytest -m slow tests/scenarios/test_viewer.py``.  Skipped, with the reason,
where the system Chromium (``chromium`` / ``chromium-browser``, e.g.
``apt-get install chromium``) or Playwright is missing; Playwright's own
browser download is not used.

``FLEXBOOM_VIEWER_SCREENSHOT=PATH`` keeps the loaded viewer's screenshot.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import quote

import numpy as np
import pytest

pytestmark = pytest.mark.slow

CHROMIUM_ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]
#: The longest the loaded viewer is polled for its plots (s; ~20-60 s on 2 busy cores).
LOAD_S = 180.0
#: Plot-line pixels that show the plots hold data (one series line across a plot is ~400 pixels).
MIN_LINE_PIXELS = 300
LINE_TOLERANCE = 25


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_port(port: int, timeout_s: float) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port} after {timeout_s:g} s")


def _image(png: bytes) -> np.ndarray:
    from io import BytesIO

    from PIL import Image

    return np.asarray(Image.open(BytesIO(png)).convert("RGB")).astype(int)


def plotted_pixels(image: np.ndarray) -> int:
    """Pixels of the plots' first series colours (the signal table's blue and red lines, :data:`PALETTE`
    0 and 3): none on a viewer whose plots are empty (no timeline, no data yet) -- the viewer's own
    chrome (its selection chip, its warnings) has no pixel that close to them."""
    from scenarios.signals import PALETTE

    near = [np.abs(image - np.array(PALETTE[k])).max(axis=2) < LINE_TOLERANCE for k in (0, 3)]
    return int(np.logical_or(*near).sum())


def _screenshot(browser, url: str, wait_s: float, *, until_plotted: bool = False) -> np.ndarray:
    """The page after ``wait_s``; with ``until_plotted``, polled (every 2 s, at most :data:`LOAD_S`) until the
    recording's timeline is loaded and its plots are drawn (:func:`plotted_pixels` at least
    :data:`MIN_LINE_PIXELS`): an event on the page, not a guess of how long the wasm viewer takes."""
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    try:
        page.goto(url)
        page.wait_for_selector("canvas", timeout=30_000)
        if not until_plotted:
            page.wait_for_timeout(int(wait_s * 1000))
            return _image(page.screenshot())
        end = time.monotonic() + LOAD_S
        while True:
            image = _image(page.screenshot())
            if plotted_pixels(image) >= MIN_LINE_PIXELS or time.monotonic() > end:
                return image
            page.wait_for_timeout(2000)
    finally:
        page.close()


def test_recording_loads_in_the_web_viewer(tmp_path):
    chromium = _chromium()
    if chromium is None:
        pytest.skip("no system Chromium found (chromium / chromium-browser on PATH; apt-get install chromium)")
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (the viewer extra)")
    rerun = Path(sys.executable).with_name("rerun")
    if not rerun.exists():
        pytest.skip(f"no rerun script beside {sys.executable}")
    from scenarios.runner import RunConfig, run

    out = tmp_path / "m1"
    run(RunConfig("measurement1", duration_s=2.0, seed=0, out_dir=out))
    web, grpc = _free_port(), _free_port()
    # Its own session: the rerun script starts a child binary that holds the ports; both end with the group.
    server = subprocess.Popen(
        [str(rerun), "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", str(web), "--port", str(grpc),
         str(out / "recording.rrd")],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        _wait_port(web, 60.0)
        _wait_port(grpc, 60.0)
        base = f"http://127.0.0.1:{web}/"
        with_data = base + "?url=" + quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
        with sync_api.sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, headless=True, args=CHROMIUM_ARGS)
            try:
                loaded = _screenshot(browser, with_data, 0.0, until_plotted=True)
                empty = _screenshot(browser, base + "?url=" + quote(f"rerun+http://127.0.0.1:{_free_port()}/proxy",
                                                                    safe=""), 8.0)
            finally:
                browser.close()
    finally:
        try:
            os.killpg(server.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait(timeout=10)
    keep = os.environ.get("FLEXBOOM_VIEWER_SCREENSHOT")
    if keep:
        from PIL import Image

        Image.fromarray(loaded.astype(np.uint8)).save(keep)
    lines = plotted_pixels(loaded)
    assert lines >= MIN_LINE_PIXELS, (f"the viewer's plots show no data after {LOAD_S:g} s ({lines} plot-line "
                                      f"pixels; FLEXBOOM_VIEWER_SCREENSHOT=PATH keeps the screenshot)")
    assert plotted_pixels(empty) < MIN_LINE_PIXELS // 10  # the measure itself: none on a viewer without data
    assert loaded.std() > 5.0
    differs = (np.abs(loaded - empty).max(axis=2) > 40).mean()
    assert differs > 0.02, f"the loaded viewer looks like the viewer with no data ({differs:.1%} of pixels differ)"
    # The plots' series colours (the signal table's blue / green / orange / red lines) are on the page.
    colourful = (loaded.max(axis=2) - loaded.min(axis=2)) > 80
    assert colourful.mean() > 0.002, "no coloured plot lines on the loaded viewer"
