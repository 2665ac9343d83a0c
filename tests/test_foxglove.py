"""The Foxglove view, over the Foxglove WebSocket protocol as the app speaks it (subprotocol foxglove.sdk.v1),
against the running sim graph: the graph's channels advertised with their ROS 2 schemas, /joint_states decoded from
its CDR to what an rclpy subscriber gets, the URDF asset, and link transforms that close every chain.
"""
from __future__ import annotations

import asyncio
import json
import struct
import time

import aiohttp
import numpy as np
import pytest
from graph_tools import assert_clean_exit, free_port, sim_graph, start
from rclpy.serialization import deserialize_message
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from hexa_cli.probe import Probe
from hexa_description.paths import urdf_path
from hexa_kinematics import HexaKinematics
from hexa_msgs_py import names

pytestmark = [pytest.mark.slow, pytest.mark.graph]

MESSAGE_DATA, FETCH_ASSET_RESPONSE = 0x01, 0x04   # server binary opcodes of the protocol
RATE_HZ, WINDOW_S = 100.0, 3.0   # the node's forwarding rate; how long the client receives


def test_foxglove_sees_the_graph(tmp_path):
    port = free_port()
    graph = sim_graph(tmp_path, foxglove=True, hexa_foxglove={"port": port, "rate_hz": RATE_HZ},
                      hexa_trajectory={"start_delay": 1.0})
    probe = Probe({names.JOINT_STATES: JointState})
    launcher = start(graph)
    try:
        assert probe.wait_for(names.JOINT_STATES, 1, timeout=60.0), "no joint states"
        async def scenario() -> dict:
            out = {"messages": {}, "text": []}
            async with aiohttp.ClientSession() as session:
                deadline = time.monotonic() + 60.0
                while True:
                    try:
                        ws = await session.ws_connect(f"http://127.0.0.1:{port}/", protocols=("foxglove.sdk.v1",))
                        break
                    except aiohttp.ClientError:
                        assert time.monotonic() < deadline, "the Foxglove server never listened"
                        await asyncio.sleep(0.5)
                out["protocol"] = ws.protocol
                channels = {}
                while {names.JOINT_STATES, "/tf"} - set(channels):
                    msg = json.loads((await asyncio.wait_for(ws.receive(), 30.0)).data)
                    out["text"].append(msg["op"])
                    if msg["op"] == "advertise":
                        channels |= {c["topic"]: c for c in msg["channels"]}
                out["channels"] = channels
                await ws.send_str(json.dumps({"op": "subscribe", "subscriptions": [
                    {"id": 1, "channelId": channels[names.JOINT_STATES]["id"]},
                    {"id": 2, "channelId": channels["/tf"]["id"]}]}))
                await ws.send_str(json.dumps({"op": "fetchAsset", "uri": "package://hexa_description/urdf/hexa.urdf",
                                              "requestId": 7}))
                await ws.send_str(json.dumps({"op": "fetchAsset", "uri": "file:///etc/passwd", "requestId": 8}))
                assets = {}
                t_end = time.monotonic() + WINDOW_S
                while time.monotonic() < t_end:
                    msg = await asyncio.wait_for(ws.receive(), 10.0)
                    if msg.type != aiohttp.WSMsgType.BINARY:
                        continue
                    data = msg.data
                    if data[0] == MESSAGE_DATA:
                        sub, _ = struct.unpack_from("<IQ", data, 1)
                        out["messages"].setdefault(sub, []).append(bytes(data[13:]))
                        out.setdefault("received", {}).setdefault(sub, []).append(time.monotonic())
                    elif data[0] == FETCH_ASSET_RESPONSE:
                        request, status, length = struct.unpack_from("<IBI", data, 1)
                        assets[request] = (status, bytes(data[10 + length:]), bytes(data[10:10 + length]))
                out["assets"] = assets
                await ws.close()
            return out

        out = asyncio.run(scenario())
        # the node forwards the newest sample, which the probe (a Python executor, deep queue, on the same loaded
        # cores) may not have taken yet: wait until it has the last one Foxglove delivered
        last = deserialize_message(out["messages"][1][-1], JointState).header.stamp
        deadline = time.monotonic() + 10.0
        while True:
            seen = {stamp_ns(m.header.stamp): m for _, m in probe.take(names.JOINT_STATES)}
            if stamp_ns(last) in seen or time.monotonic() > deadline:
                break
            time.sleep(0.1)
    finally:
        codes = launcher.stop()
        probe.close()
    assert_clean_exit(launcher, codes)
    assert out["protocol"] == "foxglove.sdk.v1" and out["text"][0] == "serverInfo"
    js = out["channels"][names.JOINT_STATES]
    assert (js["encoding"], js["schemaName"], js["schemaEncoding"]) == ("cdr", "sensor_msgs/msg/JointState",
                                                                         "ros2msg")
    assert js["schema"].startswith("std_msgs/Header header\nstring[] name\nfloat64[] position")
    assert out["channels"]["/tf"]["schemaName"] == "tf2_msgs/msg/TFMessage"
    for topic in (names.JOINT_REFERENCE, names.PLATE_POSE, names.FT_WRENCH, names.DIAGNOSTICS):
        assert topic in out["channels"], sorted(out["channels"])
    # /joint_states over Foxglove decodes to what the rclpy subscriber received, message for message
    decoded = [deserialize_message(b, JointState) for b in out["messages"][1]]
    assert len(decoded) > 100
    # judged from the probe's first message on (its reliable reader may be matched later than the node's)
    decoded = [m for m in decoded if stamp_ns(m.header.stamp) >= min(seen)]
    assert len(decoded) > 100
    matched = 0
    for m in decoded:
        twin = seen.get(stamp_ns(m.header.stamp))
        if twin is not None:
            matched += 1
            assert list(m.name) == list(twin.name) and list(m.position) == list(twin.position)
            assert list(m.velocity) == list(twin.velocity)
    assert matched >= 0.9 * len(decoded), (matched, len(decoded))
    # the URDF as an asset (status 0); an unknown URI refused (status 1)
    status, data, _ = out["assets"][7]
    assert status == 0 and data == urdf_path().read_bytes()
    assert out["assets"][8][0] == 1
    # the link transforms close every chain: each rod's far end, through base -> arm -> fork -> rod, lands on the
    # plate's A_i through base -> plate, and the plate sits where FK of the same joint state puts it
    typestore = get_typestore(Stores.ROS2_JAZZY)
    kin = HexaKinematics()
    tfs = [typestore.deserialize_cdr(b, "tf2_msgs/msg/TFMessage") for b in out["messages"][2]]
    # the node forwards /tf at rate_hz: at least 70 % of rate_hz from the first one received on (the margin for a
    # loaded host's late timer ticks: a clean clone's loaded run forwarded 232 over 2.95 s, 79 %, past 80 %).
    # Judged over the window's whole 3 s, a clean clone's run received 239 of 300:
    # the node computes /tf once a client subscribed, so the first came late (idle here: 265-300 over 2.89-2.95 s)
    received = out["received"][2]
    span = received[-1] - received[0]
    print(f"forwarded at rate_hz {RATE_HZ}: /tf {len(tfs)} over {span:.2f} s from the first, /joint_states "
          f"{len(decoded)}")
    assert span >= 0.5 * WINDOW_S and len(tfs) - 1 >= 0.7 * RATE_HZ * span, (len(tfs), span, RATE_HZ)
    worst_closure = worst_fk = 0.0
    for tf in tfs[-5:]:
        frames = {t.child_frame_id: t for t in tf.transforms}
        assert set(frames) >= {f"{link}_{i}" for link in ("arm", "fork", "rod") for i in range(1, 7)} | {
            "plate", "ft_sensor", "tool"}
        plate_t, plate_r = in_base(frames, "plate")
        for i in range(6):
            rod_t, rod_r = in_base(frames, f"rod_{i + 1}")
            end = rod_t + rod_r.apply([kin.geometry.rod_lengths[i], 0.0, 0.0])
            a_i = plate_t + plate_r.apply(np.array(kin.geometry.plate_joints[i]))
            worst_closure = max(worst_closure, float(np.linalg.norm(end - a_i)))
        stamp = tf.transforms[0].header.stamp
        twin = seen[stamp_ns(stamp)]
        fk = kin.forward([twin.position[list(twin.name).index(n)] for n in names.JOINT_NAMES])
        worst_fk = max(worst_fk, float(np.abs(plate_t - fk[:3]).max()))
    assert worst_closure <= 1e-9 and worst_fk <= 1e-9, (worst_closure, worst_fk)


def stamp_ns(stamp) -> int:
    return stamp.sec * 10 ** 9 + stamp.nanosec


def in_base(frames: dict, child: str) -> tuple[np.ndarray, Rotation]:
    """(origin [m], axes) of frame ``child`` in base_link, composing the TransformStamped ``frames`` (by child)."""
    t = frames[child]
    tr, q = t.transform.translation, t.transform.rotation
    here = (np.array([tr.x, tr.y, tr.z]), Rotation.from_quat([q.x, q.y, q.z, q.w]))
    if t.header.frame_id == "base_link":
        return here
    up_t, up_r = in_base(frames, t.header.frame_id)
    return up_t + up_r.apply(here[0]), up_r * here[1]
