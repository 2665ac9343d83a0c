"""The ``hexa_panel`` node: the operator panel (the paper's Fig. 13) served to a browser.

HTTP and one WebSocket (aiohttp, in a thread of its own) on ``host``:``port``. The node only subscribes, calls
services and sets parameters: it never publishes to the control loop. The fast topics are sampled: the newest
message of each is taken and converted ``update_rate_hz`` times a second (:class:`hexa_msgs_py.node.LatestSamples`,
not a callback per message), into the ``state`` message sent to every open page (:mod:`hexa_panel.live`). What a
page may ask, and who may: :mod:`hexa_panel.protocol`.

Parameters: ``host`` 127.0.0.1, ``port`` 8080, ``token`` (bound to another address than loopback: empty = a new
random token, printed at start-up), ``update_rate_hz`` 20.
"""
from __future__ import annotations

import asyncio
import json
import threading
from dataclasses import dataclass
from pathlib import Path

from aiohttp import WSMsgType, web
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, WrenchStamped
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from hexa_msgs_py import names, qos
from hexa_msgs_py.node import LatestSamples, run
from hexa_msgs_py.params import declare
from hexa_msgs_py.spec import spec

from .live import LiveState
from .protocol import ACTIONS, EDITABLE_NODES, Access, ProtocolError, Request, parse_request

__all__ = ["PanelParams", "PanelNode", "main", "COMPOSABLE"]

STATIC = Path(__file__).resolve().parent / "static"
CALL_TIMEOUT = 5.0   # [s] a service or parameter call unanswered this long is reported as such
DISCOVERY_WAIT = 3.0  # [s] how long a request waits for its service to be discovered (a graph just started)
# the fast topics, sampled at the update rate
FAST = {"joints": (JointState, names.JOINT_STATES), "reference": (JointState, names.JOINT_REFERENCE),
        "pose": (PoseStamped, names.PLATE_POSE), "desired": (PoseStamped, names.POSE_DESIRED),
        "wrench": (WrenchStamped, names.FT_WRENCH)}
_TYPE_NAMES = {ParameterType.PARAMETER_BOOL: "bool", ParameterType.PARAMETER_INTEGER: "integer",
               ParameterType.PARAMETER_DOUBLE: "double", ParameterType.PARAMETER_STRING: "string"}


@dataclass(frozen=True)
class PanelParams:
    host: str = spec("127.0.0.1", "address the panel listens on (loopback: no token needed)", read_only=True)
    port: int = spec(8080, "TCP port of the panel's HTTP and WebSocket", low=1, high=65535, read_only=True)
    token: str = spec("", "the token commands need off loopback (empty: a new random one, printed at start-up)",
                      read_only=True)
    update_rate_hz: float = spec(20.0, "state messages sent to each page per second [Hz]", low=1.0, high=60.0,
                                 read_only=True)


class PanelNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("hexa_panel", **kwargs)
        self.params = p = declare(self, PanelParams).value
        self.access = Access(p.host, p.port, p.token)
        self.live = LiveState()
        self._samples = LatestSamples(self, {topic: kind for kind, topic in FAST.values()})
        self.create_subscription(DiagnosticArray, names.DIAGNOSTICS, self.live.on_diagnostics, qos.DIAGNOSTICS_QOS)
        self.create_subscription(DiagnosticArray, "/hexa_supervisor/iteration", self.live.on_iteration,
                                 qos.DIAGNOSTICS_QOS)
        kinds = {a.service: ChangeState if a.transition else Trigger for a in ACTIONS.values()}
        self._triggers = {service: self.create_client(kind, service) for service, kind in kinds.items()}
        self._param_clients = {n: AsyncParameterClient(self, n) for n in EDITABLE_NODES}
        self._snapshot = json.dumps(self.live.snapshot())
        self.create_timer(1.0 / p.update_rate_hz, self._update)
        self._pages: set[web.WebSocketResponse] = set()
        self._loop = asyncio.new_event_loop()
        self._started = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._serve, name="hexa_panel_http", daemon=True)
        self._thread.start()
        self._started.wait(10.0)
        if self._error is not None:
            raise RuntimeError(f"the panel cannot listen on {p.host}:{p.port}: {self._error}") from self._error
        token = f"; commands need the token {self.access.token}" if self.access.token_required else ""
        self.get_logger().info(f"panel at http://{p.host}:{p.port}/{token}")

    # --- the live state (rclpy thread) --------------------------------------------------------------------
    def _update(self) -> None:
        for key, (kind, topic) in FAST.items():
            data = self._samples.take(topic)
            if data is not None:
                getattr(self.live, f"on_{key}")(deserialize_message(data, kind))
        self._snapshot = json.dumps(self.live.snapshot())

    # --- the server (its own thread and event loop) -------------------------------------------------------
    def _serve(self) -> None:
        asyncio.set_event_loop(self._loop)
        app = web.Application(middlewares=[self._check_host])
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._websocket)
        app.router.add_static("/static", STATIC)
        self._runner = web.AppRunner(app, access_log=None)
        try:
            self._loop.run_until_complete(self._runner.setup())
            site = web.TCPSite(self._runner, self.params.host, self.params.port)
            self._loop.run_until_complete(site.start())
        except OSError as err:
            self._error = err
            self._started.set()
            return
        self._broadcaster = self._loop.create_task(self._broadcast())
        self._started.set()
        self._loop.run_forever()

    @web.middleware
    async def _check_host(self, request: web.Request, handler):
        reason = self.access.check_host(request.headers.get("Host"))
        if reason is not None:
            return web.Response(status=403, text=reason)
        return await handler(request)

    async def _index(self, _request: web.Request) -> web.Response:
        return web.FileResponse(STATIC / "index.html")

    async def _websocket(self, request: web.Request) -> web.StreamResponse:
        reason = self.access.check_origin(request.headers.get("Origin"), request.headers.get("Host"))
        if reason is not None:
            return web.Response(status=403, text=reason)
        ws = web.WebSocketResponse(max_msg_size=4 * 4096, heartbeat=10.0)
        await ws.prepare(request)
        self._pages.add(ws)
        await ws.send_str(json.dumps({"type": "hello", "token_required": self.access.token_required,
                                      "actions": {k: a.label for k, a in ACTIONS.items()},
                                      "editable": list(EDITABLE_NODES)}))
        try:
            async for msg in ws:
                if msg.type != WSMsgType.TEXT:
                    await ws.send_str(json.dumps({"type": "reply", "id": 0, "ok": False,
                                                  "message": "refused: the panel takes JSON text messages only"}))
                    continue
                await ws.send_str(json.dumps(await self._answer(msg.data)))
        finally:
            self._pages.discard(ws)
        return ws

    async def _broadcast(self) -> None:
        period, sent = 1.0 / self.params.update_rate_hz, None
        while True:
            await asyncio.sleep(period)
            snapshot = self._snapshot
            if snapshot is sent:
                continue
            sent = snapshot
            for ws in list(self._pages):
                if not ws.closed:
                    try:
                        await ws.send_str(snapshot)
                    except ConnectionError:
                        self._pages.discard(ws)

    # --- requests -----------------------------------------------------------------------------------------
    async def _answer(self, text: str) -> dict:
        try:
            request = parse_request(text)
        except ProtocolError as err:
            return {"type": "reply", "id": 0, "ok": False, "message": f"refused: {err}"}
        reason = self.access.check_command(request)
        if reason is not None:
            return {"type": "reply", "id": request.id, "ok": False, "message": reason}
        try:
            if request.op == "action":
                ok, message = await self._action(request)
            elif request.op == "set_parameter":
                ok, message = await self._set_parameter(request)
            else:
                return {"type": "parameters", "id": request.id, "nodes": await self._list_parameters()}
        except asyncio.TimeoutError:
            ok, message = False, f"no answer within {CALL_TIMEOUT} s"
        return {"type": "reply", "id": request.id, "ok": ok, "message": message}

    async def _wait(self, future):
        """The result of an rclpy future, awaited on this thread's event loop."""
        done = self._loop.create_future()

        def settle(f) -> None:   # on this loop's thread
            if done.done():
                return
            if f.exception() is not None:
                done.set_exception(f.exception())
            else:
                done.set_result(f.result())

        future.add_done_callback(lambda f: self._loop.call_soon_threadsafe(settle, f))
        return await asyncio.wait_for(done, CALL_TIMEOUT)

    async def _discovered(self, ready) -> bool:
        """``ready()``, waiting up to DISCOVERY_WAIT for it."""
        deadline = self._loop.time() + DISCOVERY_WAIT
        while not ready():
            if self._loop.time() > deadline:
                return False
            await asyncio.sleep(0.05)
        return True

    async def _action(self, request: Request) -> tuple[bool, str]:
        action = ACTIONS[request.action]
        client = self._triggers[action.service]
        if not await self._discovered(client.service_is_ready):
            return False, f"{action.service} is not available in this graph ({action.label})"
        if action.transition:
            transition = Transition(id=getattr(Transition, f"TRANSITION_{action.transition.upper()}"))
            result = await self._wait(client.call_async(ChangeState.Request(transition=transition)))
            return result.success, f"{action.transition}: {'done' if result.success else 'refused by the node'}"
        result = await self._wait(client.call_async(Trigger.Request()))
        return result.success, result.message

    async def _set_parameter(self, request: Request) -> tuple[bool, str]:
        client = self._param_clients[request.node]
        if not await self._discovered(client.services_are_ready):
            return False, f"{request.node} is not running (no parameter services)"
        current = (await self._wait(client.get_parameters([request.name]))).values
        if not current or current[0].type == ParameterType.PARAMETER_NOT_SET:
            return False, f"{request.node} has no parameter {request.name}"
        value = request.value
        if current[0].type == ParameterType.PARAMETER_DOUBLE and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        result = (await self._wait(client.set_parameters([Parameter(request.name, value=value)]))).results[0]
        if result.successful:
            return True, f"{request.node} {request.name} = {value!r}"
        return False, f"{request.node} refused {request.name} = {value!r}: {result.reason}"

    async def _list_parameters(self) -> dict:
        """{node: [{name, type, value, read_only, description}]} of the editable nodes that are running and answer
        within CALL_TIMEOUT; the others are left out (the page asks again while some are missing), so one slow
        node does not fail the whole listing.
        """
        out = {}
        await self._discovered(lambda: all(c.services_are_ready() for c in self._param_clients.values()))
        for node, client in self._param_clients.items():
            if not client.services_are_ready():
                continue
            try:
                listed = [n for n in (await self._wait(client.list_parameters())).result.names
                          if n not in ("use_sim_time", "start_type_description_service")]
                descriptors = (await self._wait(client.describe_parameters(listed))).descriptors
                values = (await self._wait(client.get_parameters(listed))).values
            except asyncio.TimeoutError:
                continue
            out[node] = [{"name": d.name, "type": _TYPE_NAMES.get(v.type, "other"), "value": _value(d.name, v),
                          "read_only": d.read_only, "description": d.description}
                         for d, v in zip(descriptors, values, strict=True)]
        return out

    def destroy_node(self) -> None:
        async def stop() -> None:
            self._broadcaster.cancel()
            for ws in list(self._pages):
                await ws.close()
            await self._runner.cleanup()

        if self._loop.is_running():
            asyncio.run_coroutine_threadsafe(stop(), self._loop).result(5.0)
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(5.0)
        self._samples.destroy()
        super().destroy_node()


def _value(name: str, value):
    """A ParameterValue as JSON: a bool, number or string, or None for an array (not edited here)."""
    if value.type not in _TYPE_NAMES:
        return None
    return Parameter.from_parameter_msg(ParameterMsg(name=name, value=value)).value


def main(args: list[str] | None = None) -> None:
    run(PanelNode, args)


COMPOSABLE = PanelNode
