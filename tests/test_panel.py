"""The operator panel against the running graphs, through its WebSocket as the page uses it (hexa_panel): the live
values stream and change, SET ZERO POINT tares the wrench, a parameter is set and refused by the node's own
validation, learning makes an iteration row, e-stop stops the motors on the hw graph, and off loopback every
command needs the token.
"""
from __future__ import annotations

import asyncio
import json
import time

import aiohttp
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, WrenchStamped
from graph_tools import (
    EmulatorProcess,
    assert_clean_exit,
    bridge_values,
    free_port,
    hw_graph,
    sim_graph,
    start,
    wait_until,
)
from sensor_msgs.msg import JointState

from hexa_cli.probe import Probe, get_parameter
from hexa_description import load_ft_sensor, load_geometry, load_motors
from hexa_msgs_py import names
from hexa_msgs_py.convert import stamp_to_seconds
from hexa_panel.browser import open_panel

pytestmark = [pytest.mark.slow, pytest.mark.graph]

TARED_READINGS = 400   # /ft_sensor/wrench after the tare, for its mean (200 Hz: 2 s)
# what the page must carry for automated checks (the table; param-motor_1_pid-kp is built from the
# parameter list the node sends, checked in the browser test)
ITERATION = "/hexa_supervisor/iteration"   # the learning's iterations (DiagnosticArray, one status each)
TEST_IDS = ("joint-angles", "plate-pose", "ft-wrench", "state", "btn-zero-ft", "btn-start-learning",
            "btn-stop-learning", "btn-estop", "param-apply", "message", "btn-run-helix", "btn-run-touch")


class Page:
    """A WebSocket client of the panel, as its page: the states it received, and requests with their replies."""

    def __init__(self, ws) -> None:
        self.ws, self.states, self.refusals, self._id = ws, [], [], 0
        self._replies: dict[int, asyncio.Future] = {}
        self._reader = asyncio.ensure_future(self._read())

    async def _read(self) -> None:
        async for msg in self.ws:
            m = json.loads(msg.data)
            if m["type"] == "state":
                m["received"] = time.monotonic()
                self.states.append(m)
            elif m["type"] in ("reply", "parameters") and m["id"] in self._replies:
                self._replies.pop(m["id"]).set_result(m)
            elif m["type"] == "reply" and m["id"] == 0:   # a message the panel could not read
                self.refusals.append(m)

    async def ask(self, request: dict, token: str = "") -> dict:
        self._id += 1
        future = asyncio.get_running_loop().create_future()
        self._replies[self._id] = future
        await self.ws.send_str(json.dumps(request | {"id": self._id, "token": token}))
        return await asyncio.wait_for(future, 15.0)

    async def states_over(self, seconds: float) -> list[dict]:
        t0 = time.monotonic()
        await asyncio.sleep(seconds)
        return [s for s in self.states if s["received"] >= t0]


async def listing(page: Page, node: str = "/motor_1_pid", attempts: int = 5) -> dict:
    """The parameter listing once it holds ``node``, asked again while it does not, as the page does (a node that
    did not answer in time is left out of a listing).
    """
    for _ in range(attempts):
        reply = await page.ask({"op": "list_parameters"})
        if node in reply.get("nodes", {}):
            break
        await asyncio.sleep(2.0)
    return reply


async def open_page(session, port: int, host: str = "127.0.0.1", timeout: float = 60.0) -> Page:
    """The page's WebSocket, once the panel listens (its node starts with the graph)."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            ws = await session.ws_connect(f"http://{host}:{port}/ws", origin=f"http://{host}:{port}")
            break
        except aiohttp.ClientConnectorError:
            assert time.monotonic() < deadline, f"the panel never listened on {host}:{port}"
            await asyncio.sleep(0.5)
    hello = json.loads((await ws.receive()).data)
    assert hello["type"] == "hello"
    return Page(ws)


async def wait_for_state(page: Page, ready, timeout: float = 60.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if page.states and ready(page.states[-1]):
            return page.states[-1]
        await asyncio.sleep(0.1)
    raise AssertionError(f"no such state within {timeout} s; last: {page.states[-1] if page.states else None}")


def numbers(page, test_id: str) -> np.ndarray:
    """The numbers an element of the page shows as text."""
    text = page.get_by_test_id(test_id).inner_text().split()
    return np.array([float(v) for v in text]) if text and text != ["-"] else np.array([])


def sample(page, test_id: str, seconds: float, every: float = 0.05) -> np.ndarray:
    rows, t_end = [], time.monotonic() + seconds
    while time.monotonic() < t_end:
        values = numbers(page, test_id)
        if values.size:
            rows.append(values)
        time.sleep(every)
    return np.array(rows)


def reply_after(page, click) -> str:
    """The message element's text once it changed after ``click()``."""
    page.evaluate("document.querySelector('[data-testid=message]').textContent = ''")
    click()
    page.wait_for_function("document.querySelector('[data-testid=message]').textContent !== ''", timeout=15000)
    return page.get_by_test_id("message").inner_text()


def test_the_panel_in_a_browser_on_the_sim_graph(tmp_path):
    """Headless Chromium (Debian's, through playwright) on the panel of the running sim graph (PyBullet: its F/T
    sensor reads the tool's weight, which the tare removes; the trajectory holds home until the page runs the
    touch).
    """
    port = free_port()
    graph = sim_graph(tmp_path, backend="pybullet", clock="wall", panel=True, hexa_panel={"port": port},
                      hexa_trajectory={"autostart": False, "segment_time": 2.0})
    probe = Probe({names.FT_WRENCH: WrenchStamped, names.POSE_DESIRED: PoseStamped, ITERATION: DiagnosticArray})
    launcher = start(graph)
    out = {}
    try:
        with open_panel(port) as page:
            out["ids"] = [tid for tid in TEST_IDS if page.get_by_test_id(tid).count() != 1]
            page.get_by_test_id("param-motor_1_pid-kp").wait_for(timeout=30000)
            # the tare at rest: each arm within one encoder count for 1 s (the PIDs lift the plate home first; the
            # hold then limit-cycles by a count on some arm: measured, ten 1 s spans of 0.0064 rad in a row)
            spans, count = [], load_motors().encoder_resolution
            for _ in range(10):
                spans.append(float(np.ptp(sample(page, "joint-angles", 1.0), axis=0).max()))
                if spans[-1] <= count + 1e-4:   # the page shows 4 decimals
                    break
            else:
                pytest.fail(f"the arms did not rest for 1 s within 10 s of samples (spans [rad]: {spans})")
            # the plots of the held pose are drawn: a finite y range around the values shown (flat signals, no x_d
            # yet: a NaN for it made the range NaN and the plate's plot empty, report/panel_touch.png)
            out["rest_values"] = {"joints": numbers(page, "joint-angles"), "pose": numbers(page, "plate-pose")[:3]}
            out["scales"] = page.evaluate("() => Object.fromEntries(['joints', 'pose'].map((k) => [k, "
                                          "[plots[k].chart.scales.y.min, plots[k].chart.scales.y.max, "
                                          "plots[k].data[0].length]]))")
            out["before_tare"] = sample(page, "ft-wrench", 1.0)
            out["tare"] = reply_after(page, page.get_by_test_id("btn-zero-ft").click)
            time.sleep(0.5)
            since = time.monotonic()
            out["after_tare"] = sample(page, "ft-wrench", 2.0)
            # the first TARED_READINGS after the tare, however long a loaded host takes to deliver them
            after = lambda: [m for t, m in probe.take(names.FT_WRENCH) if t >= since]   # noqa: E731
            wait_until(lambda: len(after()) >= TARED_READINGS, 20.0)
            out["after_tare_dds"] = np.array([[m.wrench.force.x, m.wrench.force.y, m.wrench.force.z]
                                              for m in after()[:TARED_READINGS]])
            kp = get_parameter(probe, "/motor_1_pid", "kp")
            out["kp"] = round(kp * 1.05, 6)
            page.get_by_test_id("param-motor_1_pid-kp").fill(str(out["kp"]))
            out["set"] = reply_after(page, page.get_by_test_id("param-apply").click)
            out["kp_read"] = get_parameter(probe, "/motor_1_pid", "kp")
            page.get_by_test_id("param-motor_1_pid-kp").fill("-1")
            out["refused"] = reply_after(page, page.get_by_test_id("param-apply").click)
            out["kp_after_refusal"] = get_parameter(probe, "/motor_1_pid", "kp")
            out["start"] = reply_after(page, page.get_by_test_id("btn-start-learning").click)
            time.sleep(1.0)
            out["stop"] = reply_after(page, page.get_by_test_id("btn-stop-learning").click)
            page.wait_for_function("document.querySelectorAll('#iterations tbody tr').length > 0", timeout=10000)
            out["rows"] = [[c.inner_text() for c in row.locator("td").all()]
                           for row in page.locator("#iterations tbody tr").all()]
            wait_until(lambda: probe.take(ITERATION), 5.0)   # the probe's copy may come after the page's
            out["iterations"] = [{v.key: v.value for v in st.values} for _, m in probe.take(ITERATION)
                                 for st in m.status]
            out["estop_sim"] = reply_after(page, page.get_by_test_id("btn-estop").click)
            out["state"] = page.get_by_test_id("state").inner_text()
            out["z_before_touch"] = numbers(page, "plate-pose")[2]
            out["touch"] = reply_after(page, page.get_by_test_id("btn-run-touch").click)
            out["helix_during_touch"] = reply_after(page, page.get_by_test_id("btn-run-helix").click)
            out["moving"] = sample(page, "joint-angles", 2.0)   # the first move: 2 s down
            # the dwell at the bottom, in the graph's time: from 0.5 s after x_d reached it, for 1 s of its 2 s
            x_d = lambda: [m.pose.position.z for _, m in probe.take(names.POSE_DESIRED)]   # noqa: E731
            out["touch_depth"] = get_parameter(probe, "/hexa_trajectory", "touch_depth")
            bottom = x_d()[0] - out["touch_depth"] + 1e-9
            assert wait_until(lambda: x_d()[-1] <= bottom, 20.0) is not None, (x_d()[-1], bottom)
            time.sleep(0.5)
            out["moving_pose"] = sample(page, "plate-pose", 1.0)
    finally:
        codes = launcher.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
    # the touch's depth: the mean z the page showed in the dwell. (Sampled over the 2 s after the 2 s move down before:
    # a loaded CI host ran the PyBullet plant slower than the wall clock, as it pauses through stalls, the window
    # caught the end of the move, and the mean said 12.0 mm)
    depth = out["z_before_touch"] - out["moving_pose"][:, 2].mean() if len(out["moving_pose"]) else float("nan")
    print(f"tare: before {out['before_tare'][:, :3].mean(axis=0).round(3)} N, after over DDS "
          f"{out['after_tare_dds'].mean(axis=0).round(4)} N ({len(out['after_tare_dds'])} readings), on the page "
          f"{out['after_tare'][:, :3].mean(axis=0).round(4)} N; kp {out['kp']} read back {out['kp_read']}; refused: "
          f"{out['refused']!r}; touch depth {depth * 1e3:.2f} mm; {out['rows']} iteration row(s)")
    assert not out["ids"], f"test ids missing or repeated: {out['ids']}"
    for plot, (low, high, samples) in out["scales"].items():
        shown = out["rest_values"][plot]
        assert samples > 0 and low is not None and high is not None and low < shown.min() and shown.max() < high, \
            (plot, out["scales"][plot], shown)
    # SET ZERO POINT: the tool's weight before, ~0 after (mean over 1 s, each force axis within 0.05 N); the reply
    # is the plant's, forwarded by the supervisor, with the offset it removed: the reading before it, within the
    # noise of the page's 1 s (20 updates of 0.15 N 1-sigma on z: 0.034 N) and of the tare's own 0.5 s (0.015 N)
    noise = np.array(load_ft_sensor().force_noise)
    weight = load_geometry().inertia.tool.mass * 9.81     # what the sensor carries below it [N]
    assert out["tare"].startswith("forwarded to /hexa_plant/") and "F/T zeroed; removed offset" in out["tare"], \
        out["tare"]
    removed = np.array(json.loads(out["tare"].split("removed offset [N, N m] ", 1)[1].split("]", 1)[0] + "]"))
    before = out["before_tare"][:, :3].mean(axis=0)
    page_updates = len(np.unique(out["before_tare"][:, :3], axis=0))
    # the tool hangs below the sensor: -z, within 4 sigma of the page's mean (measured -0.459 N; a clean clone's
    # loaded run -0.589 N, which a bound of 10 % of the weight, 1.4 sigma, failed)
    assert abs(before[2] + weight) <= 4 * noise[2] / np.sqrt(page_updates) + 0.01, (before, weight, page_updates)
    assert np.all(np.abs(removed[:3] - before) <= 4 * noise * np.sqrt(1 / page_updates + 1 / 100) + 5e-4), (
        removed, before, page_updates)
    # The bound is judged on the wrench as it crosses DDS (200 Hz: 400 readings in 2 s on an idle host; a loaded CI
    # host delivered 190 in those 2 s, so the test waits for the 400), the page's values against it. A mean over
    # the page's 20 updates a second carries the sensor's noise (ft_sensor.yaml: 0.15 N 1-sigma on z, so 0.034 N
    # for 20 updates, 0.024 N for 40): judged on 1 s of the page, the 0.05 N bound failed about one run in six
    # (seen: 0.066 N on z), from noise, not from the tare. The tare's own error on z is 0.015 N (1-sigma: the mean
    # of 100 readings over its 0.5 s window), the mean of 400 readings 0.0075 N: 0.05 N is 3 sigma.
    dds = out["after_tare_dds"].mean(axis=0)
    assert len(out["after_tare_dds"]) == TARED_READINGS and np.abs(dds).max() <= 0.05, (len(out["after_tare_dds"]),
                                                                                        dds)
    updates = np.unique(out["after_tare"][:, :3], axis=0)   # the page shows that zero, within 4 sigma of its mean
    shown = updates.mean(axis=0)                              # (shown to 1 mN)
    assert np.all(np.abs(shown - dds) <= 4 * noise / np.sqrt(len(updates)) + 5e-4), (shown, dds, len(updates))
    # a valid kp is taken (read back by an outside client); kp = -1 is refused with the node's own reason
    assert out["kp_read"] == out["kp"], (out["set"], out["kp_read"])
    assert "refused" in out["refused"] and "out of range" in out["refused"], out["refused"]   # rclpy's, by the spec
    assert out["kp_after_refusal"] == out["kp"]
    # start/stop learning: the iteration the supervisor published, as the page's row shows it (to 3 decimals)
    assert "started" in out["start"], (out["start"], out["stop"])
    assert len(out["rows"]) == len(out["iterations"]) == 1, (out["rows"], out["iterations"])
    row, published = out["rows"][0], out["iterations"][0]
    assert row[0] == "1" and float(published["iteration"]) == 1.0, (row, published)
    for cell, key in zip(row[1:], ("damping", "stiffness", "peak_force", "final_force"), strict=True):
        assert cell == f"{float(published[key]):.3f}", (key, cell, published[key])
    # the sim graph has no e-stop: said, not pretended
    assert "not available" in out["estop_sim"], out["estop_sim"]
    assert "/motor_1_pid" in out["state"] and "/hexa_supervisor" in out["state"]
    # "run the touch" plays it: the angles change over its first 2 s, the plate goes 14 mm down (touch_depth, in
    # free space: within 2 mm, the hold's band); "run the helix" meanwhile is refused. (In free space at a
    # constant orientation the wrench moves only by its noise: nothing to judge there)
    assert out["touch"].startswith("touch started"), out["touch"]
    assert "refused" in out["helix_during_touch"] and "moves" in out["helix_during_touch"], out["helix_during_touch"]
    assert np.ptp(out["moving"], axis=0).max() > 0.01, np.ptp(out["moving"], axis=0)
    assert abs(depth - out["touch_depth"]) <= 0.002, (depth, out["touch_depth"])


def test_estop_on_the_hw_graph_stops_the_motors(tmp_path):
    """The e-stop through the panel, on the hw graph with the board emulator (its motor models) tracking the helix:
    the board latches it (its state on /diagnostics) and the arms, moving before, stand still after.
    """
    port = free_port()
    emulator = EmulatorProcess(tmp_path / "tty")
    probe = Probe({names.JOINT_STATES: JointState, names.DIAGNOSTICS: DiagnosticArray})
    try:
        launcher = start(hw_graph(tmp_path / "hw", emulator.link, panel=True, hexa_panel={"port": port},
                                  hexa_trajectory={"start_delay": 1.0}))
        try:
            async def scenario() -> dict:
                async with aiohttp.ClientSession() as session:
                    page = await open_page(session, port)
                    # the angles latched since ``since`` [s, wall clock: the bridge stamps each state with its latch
                    # on the board, mapped to this host's clock], by their stamps: a loaded host delivers some late
                    angles = lambda since: np.array([m.position for _, m in probe.take(names.JOINT_STATES)  # noqa
                                                     if stamp_to_seconds(m.header.stamp) >= since])
                    deadline = time.monotonic() + 60.0
                    while time.monotonic() < deadline:   # until the helix moves the arms
                        recent = angles(time.time() - 1.0)
                        if len(recent) > 50 and np.ptp(recent, axis=0).max() > 0.02:
                            break
                        await asyncio.sleep(0.2)
                    out = {"before": np.ptp(angles(time.time() - 1.0), axis=0)}
                    out["reply"] = await page.ask({"op": "action", "action": "estop"})
                    t_stop = time.time()
                    await asyncio.sleep(1.5)
                    out["after"] = np.ptp(angles(t_stop + 0.3), axis=0)
                    out["states"] = [v.get("board_state") for v in bridge_values(probe)]
                    await page.ws.close()
                    return out

            out = asyncio.run(scenario())
        finally:
            codes = launcher.stop()
    finally:
        emulator.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
    assert out["reply"]["ok"], out["reply"]
    assert out["before"].max() > 0.02, out["before"]
    count = load_motors().encoder_resolution
    assert out["after"].max() <= count + 1e-12, (out["after"], count)   # within one encoder count
    assert "estop" in out["states"], out["states"]


def test_off_loopback_every_command_needs_the_token(tmp_path):
    port = free_port()
    graph = sim_graph(tmp_path, panel=True, hexa_panel={"port": port, "host": "0.0.0.0", "token": "s3cret-token"},
                      hexa_trajectory={"start_delay": 60.0})
    launcher = start(graph)
    try:
        async def scenario() -> dict:
            out = {}
            async with aiohttp.ClientSession() as session:
                page = await open_page(session, port)
                try:
                    await session.ws_connect(f"http://127.0.0.1:{port}/ws", origin="http://attacker.example")
                    out["foreign_origin"] = "connected"
                except aiohttp.WSServerHandshakeError as err:
                    out["foreign_origin"] = err.status
                await wait_for_state(page, lambda s: s["joints"] is not None)
                commands = [{"op": "action", "action": a} for a in ("zero_ft", "start_learning", "stop_learning",
                                                                    "reset_learning", "reset_collision", "home")]
                commands.append({"op": "set_parameter", "node": "/motor_1_pid", "name": "kp", "value": 1.0})
                out["without"] = [await page.ask(c) for c in commands]
                out["wrong"] = [await page.ask(c, token="guess") for c in commands]
                out["read"] = await listing(page)
                out["with"] = await page.ask({"op": "action", "action": "reset_learning"}, token="s3cret-token")
                for bad in (b"\x00\xff", "{", '{"op": "action"}'):   # malformed: refused, the socket stays open
                    await (page.ws.send_bytes(bad) if isinstance(bad, bytes) else page.ws.send_str(bad))
                await asyncio.sleep(1.0)
                out["refusals"] = list(page.refusals)
                out["after_malformed"] = await listing(page)
                await page.ws.close()
            return out

        out = asyncio.run(scenario())
    finally:
        codes = launcher.stop()
    assert_clean_exit(launcher, codes)
    assert out["foreign_origin"] == 403
    assert all(not r["ok"] and "needs the panel's token" in r["message"] for r in out["without"] + out["wrong"]), \
        out["without"] + out["wrong"]
    assert "/motor_1_pid" in out["read"]["nodes"]
    assert out["with"]["ok"], out["with"]
    assert [r["message"].split(":")[0] for r in out["refusals"]] == ["refused"] * 3, out["refusals"]
    assert "/motor_1_pid" in out["after_malformed"]["nodes"]
