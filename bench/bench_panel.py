"""Panel benchmark (``make bench``): the cost of the operator panel and the Foxglove node, and what they change.

The sim graph of bench_nodes.py (PyBullet, clock wall, 200 Hz, the helix) twice, back to back: without the panel,
and with the hexa_panel node open in a browser (Debian's Chromium, headless, through playwright) and the
hexa_foxglove node with a Foxglove WebSocket client subscribed to every channel. Each process's CPU over the
same window of the helix, the PIDs' mean, and the helix RMS (FK of the encoders against x_d, outside client).
"""
from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import platform
import sys
import threading
from pathlib import Path

import aiohttp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_nodes import measure  # noqa: E402

from hexa_msgs_py.ports import free_port  # noqa: E402
from hexa_panel.browser import open_panel  # noqa: E402


def foxglove_client(port: int, stop: threading.Event, received: list) -> None:
    """Subscribe to every advertised channel of the Foxglove server on ``port`` and take messages until ``stop``."""
    async def run() -> None:
        async with aiohttp.ClientSession() as session:
            async with session.ws_connect(f"http://127.0.0.1:{port}/", protocols=("foxglove.sdk.v1",)) as ws:
                subscribed = 0
                while not stop.is_set():
                    try:
                        msg = await asyncio.wait_for(ws.receive(), 0.5)
                    except asyncio.TimeoutError:
                        continue
                    if msg.type == aiohttp.WSMsgType.TEXT:
                        m = json.loads(msg.data)
                        if m["op"] == "advertise":
                            subs = [{"id": subscribed + k, "channelId": c["id"]} for k, c in enumerate(m["channels"])]
                            subscribed += len(subs)
                            await ws.send_str(json.dumps({"op": "subscribe", "subscriptions": subs}))
                    elif msg.type == aiohttp.WSMsgType.BINARY:
                        received.append(len(msg.data))
                    else:
                        return

    asyncio.run(run())


@contextlib.contextmanager
def watching(panel_port: int, foxglove_port: int, received: list):
    """The panel open in headless Chromium, and a Foxglove client on every channel."""
    stop = threading.Event()
    fox = threading.Thread(target=foxglove_client, args=(foxglove_port, stop, received), daemon=True)
    with open_panel(panel_port) as page:
        fox.start()
        try:
            yield page
        finally:
            stop.set()
            fox.join(5.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="measured window [s]")
    args = parser.parse_args()
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor())
    print(f"\n## The panel's cost, sim graph on PyBullet, clock wall, 200 Hz ({cpu}, {os.cpu_count()} cores)\n")
    without = measure(False, args.seconds)
    panel_port, foxglove_port, received = free_port(), free_port(), []
    with_panel = measure(False, args.seconds, viewers=watching(panel_port, foxglove_port, received), panel=True,
                         foxglove=True, hexa_panel={"port": panel_port}, hexa_foxglove={"port": foxglove_port})
    pids = lambda r: r["cpu"]["motor_pids"] / 6   # noqa: E731 - (the six share the container's process)
    print("| figure | without the panel | with the panel in a browser and a Foxglove client | goal |")
    print("| --- | --- | --- | --- |")
    panel, fox = with_panel["cpu"]["hexa_panel"], with_panel["cpu"]["hexa_foxglove"]
    print(f"| hexa_panel + hexa_foxglove | | {panel * 100:.1f} % + {fox * 100:.1f} % = {(panel + fox) * 100:.1f} % "
          f"of one core | <= 10 % |")
    print(f"| a PID node (mean of six) | {pids(without) * 100:.1f} % | {pids(with_panel) * 100:.1f} % | unchanged |")
    rest = lambda r: sum(v for k, v in r["cpu"].items() if k not in ("hexa_panel", "hexa_foxglove"))  # noqa: E731
    print(f"| the control graph | {rest(without) * 100:.0f} % | {rest(with_panel) * 100:.0f} % | unchanged |")
    print(f"| helix RMS | {without['rms'] * 1e3:.3f} mm | {with_panel['rms'] * 1e3:.3f} mm | unchanged |")
    print(f"\nthe Foxglove client received {len(received)} messages ({sum(received) / 1e3:.0f} kB)")


if __name__ == "__main__":
    main()
