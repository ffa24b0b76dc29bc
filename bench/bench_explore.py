"""Benchmark: how long ``smoothride explore`` takes to show a change, in a real browser.

Serves the explorer on a free localhost port, opens it in Debian's Chromium (headless, through
Playwright) and moves the valve-natural-frequency slider one step at a time with the keyboard.  For
each change it measures, in the page, the time from the key press to the first frame painted after
the jerk plot's data was replaced (the server's recomputation, both websocket trips and Bokeh's
update), and reads the server's own compute time beside it.  Reported per input (median, 90th
percentile, max); the issue asks for under 200 ms on the step and the bump.

    python bench/bench_explore.py [--changes 20] [--inputs step,bump,sine,iso8608]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import shutil
import socket
import statistics
import sys
import time
import urllib.request

JERK = "run:inertial valve (designed)"
LABELS = {"step": "step", "bump": "bump at a speed", "sine": "sine", "iso8608": "ISO 8608 road"}

_ARM = """(name) => {
  window.__dt = undefined;
  const m = Bokeh.documents[0].get_model_by_name(name);
  const old = m.data;
  let t0 = null;
  document.addEventListener('keydown', () => { t0 = performance.now(); }, {capture: true, once: true});
  const poll = () => {
    if (t0 !== null && m.data !== old) {
      requestAnimationFrame(() => { window.__dt = performance.now() - t0; });
    } else {
      requestAnimationFrame(poll);
    }
  };
  poll();
}"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve() -> tuple[object, str]:
    from smoothride.explore.app import start, warm_up
    from smoothride.explore.design_state import Workbench

    bench = Workbench.load()
    warm_up(bench)
    port = _free_port()
    thread = start(bench, port, "127.0.0.1", show=False, threaded=True)
    url = f"http://127.0.0.1:{port}/"
    for _ in range(150):
        try:
            with urllib.request.urlopen(url, timeout=5):
                return thread, url
        except OSError:
            time.sleep(0.2)
    raise SystemExit(f"the explorer did not answer at {url}")


def _measure(page, kind: str, changes: int) -> tuple[list[float], list[float]]:
    page.locator(".sr-kind button", has_text=LABELS[kind]).first.click()
    page.wait_for_timeout(1500)  # let the switch of input settle
    handle = page.locator(".sr-wn .noUi-handle").first
    handle.focus()
    browser_ms, server_ms = [], []
    for i in range(changes):
        page.evaluate(_ARM, JERK)
        handle.press("ArrowRight" if i % 2 == 0 else "ArrowLeft")
        page.wait_for_function("() => window.__dt !== undefined", timeout=30_000)
        browser_ms.append(page.evaluate("() => window.__dt"))
        page.wait_for_timeout(100)
        text = page.get_by_text(re.compile(r"computed in \d+ ms")).first.inner_text()
        with contextlib.suppress(IndexError, ValueError):
            server_ms.append(float(text.split("computed in")[1].split("ms")[0]))
    return browser_ms, server_ms


def _row(kind: str, values: list[float]) -> str:
    values = sorted(values)
    p90 = values[min(len(values) - 1, round(0.9 * (len(values) - 1)))]
    return f"{kind:<9} {statistics.median(values):8.0f} {p90:8.0f} {values[-1]:8.0f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=20, help="slider steps per input")
    parser.add_argument("--inputs", default="step,bump,sine,iso8608", help="comma list of step, bump, sine, iso8608")
    parser.add_argument("--chromium", default=os.environ.get("SMOOTHRIDE_CHROMIUM") or shutil.which("chromium")
                        or "/usr/bin/chromium", help="the Chromium executable")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    thread, url = _serve()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=args.chromium, headless=True, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": 1500, "height": 1000})
            page.goto(url)
            page.wait_for_function(f"() => window.Bokeh && Bokeh.documents.length > 0 && "
                                   f"Bokeh.documents[0].get_model_by_name({JERK!r}) && "
                                   f"Bokeh.documents[0].get_model_by_name({JERK!r}).data.t.length > 0",
                                   timeout=60_000)
            page.locator(".bk-tab", has_text="Response").first.click()
            results = {kind: _measure(page, kind, args.changes) for kind in args.inputs.split(",")}
            browser.close()
    finally:
        thread.stop()
    print(f"smoothride explore: time from a slider key press to the repainted jerk plot, {args.changes} changes "
          f"per input, 3 dampers (Chromium headless, {os.cpu_count()} CPUs)")
    print(f"{'input':<9} {'median':>8} {'p90':>8} {'max':>8}   [ms, in the browser]")
    for kind, (browser_ms, _) in results.items():
        print(_row(kind, browser_ms))
    print(f"{'input':<9} {'median':>8} {'p90':>8} {'max':>8}   [ms, the server's recomputation alone]")
    for kind, (_, server_ms) in results.items():
        if server_ms:
            print(_row(kind, server_ms))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
