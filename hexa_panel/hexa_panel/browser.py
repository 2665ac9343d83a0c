"""The panel in a headless browser (Debian's Chromium, driven by playwright): for the browser tests, the panel's
benchmark and the screenshots ``make demo`` puts in the report (:func:`panel_screenshots`).
"""
from __future__ import annotations

import contextlib
import tempfile
import time
from pathlib import Path

from hexa_msgs_py.ports import free_port

__all__ = ["CHROMIUM", "open_panel", "panel_screenshots"]

CHROMIUM = "/usr/bin/chromium"   # Debian's (make setup installs it)
VIEWPORT = {"width": 1600, "height": 1000}


@contextlib.contextmanager
def open_panel(port: int, timeout: float = 60.0):
    """A headless Chromium page on the panel at http://127.0.0.1:``port``/, once it serves the page and shows the
    live values (its node starts with the graph); yields the playwright page.
    """
    from playwright.sync_api import sync_playwright  # a test and demo dependency, not the node's

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM)
        try:
            page = browser.new_page(viewport=VIEWPORT)
            deadline = time.monotonic() + timeout
            while True:
                try:
                    page.goto(f"http://127.0.0.1:{port}/")
                    break
                except Exception as err:   # noqa: BLE001  (playwright's error: not listening yet)
                    if time.monotonic() > deadline:
                        raise RuntimeError(f"the panel never served its page on port {port} within {timeout} s") \
                            from err
                    time.sleep(0.5)
            page.wait_for_function("document.querySelector('[data-testid=joint-angles]').textContent.length > 2",
                                   timeout=timeout * 1000)
            yield page
        finally:
            browser.close()


def _click_until_done(page, test_id: str, timeout: float) -> str:
    """Click ``test_id`` once a second until the node does it (the message not marked refused); its reply."""
    deadline = time.monotonic() + timeout
    while True:
        page.evaluate("document.querySelector('[data-testid=message]').textContent = ''")
        page.get_by_test_id(test_id).click()
        page.wait_for_function("document.querySelector('[data-testid=message]').textContent !== ''", timeout=15000)
        message = page.get_by_test_id("message")
        if "refused" not in (message.get_attribute("class") or ""):
            return message.inner_text()
        if time.monotonic() > deadline:
            raise RuntimeError(f"{test_id}: still refused after {timeout} s: {message.inner_text()}")
        time.sleep(1.0)


def panel_screenshots(folder: Path, params: dict[str, dict], echo=print) -> list[Path]:
    """Launch the sim graph with its panel (the trajectory waiting for the page; ``params`` {node: {name: value}}
    on top: an obstacle for the touch, the impedance), and from the page: SET ZERO POINT, start learning, run the
    touch and take ``panel_touch.png`` 3 s into it (the dwell at the bottom), stop learning once it has ended (a row
    in the iterations' table), run the helix and take ``panel_helix.png`` 5 s into it. Returns the two files.
    """
    from hexa_cli.graph import load_graph, override
    from hexa_cli.launch import Launcher

    port = free_port()
    shots = [folder / "panel_touch.png", folder / "panel_helix.png"]
    with tempfile.TemporaryDirectory() as tmp:
        ours = {"hexa_panel": {"port": port}, "hexa_trajectory": {"autostart": False}}
        merged = {node: ours.get(node, {}) | params.get(node, {}) for node in ours | params}
        graph = override(load_graph("sim", {"backend": "pybullet"}), Path(tmp), merged)
        echo(f"launching the sim graph with its panel on port {port}, for the screenshots ...")
        with Launcher(graph, echo=lambda line: None), open_panel(port) as page:
            page.get_by_test_id("param-motor_1_pid-kp").wait_for(timeout=30000)
            time.sleep(2.0)   # the PIDs have taken home
            _click_until_done(page, "btn-zero-ft", 10.0)
            _click_until_done(page, "btn-start-learning", 10.0)
            started = _click_until_done(page, "btn-run-touch", 10.0)   # "touch started: <duration> s"
            duration = float(started.rsplit(": ", 1)[1].removesuffix(" s"))
            time.sleep(3.0)
            page.screenshot(path=str(shots[0]))
            time.sleep(duration - 3.0 + 0.5)   # the touch has ended
            _click_until_done(page, "btn-stop-learning", 10.0)
            _click_until_done(page, "btn-run-helix", 10.0)
            time.sleep(5.0)
            page.screenshot(path=str(shots[1]))
    return shots
