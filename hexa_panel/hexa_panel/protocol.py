"""What the panel's page may ask of the panel node, and who may ask (no rclpy here).

The page talks to the node over one WebSocket, in JSON text messages. From the page:

* ``{"op": "action", "action": A, "id": n, "token": t}``: one of :data:`ACTIONS` (a service call);
* ``{"op": "set_parameter", "node": N, "name": P, "value": v, "id": n, "token": t}``: a parameter of one of the
  :data:`EDITABLE_NODES`, set through the node's own parameter service (its validation answers);
* ``{"op": "list_parameters", "id": n}``: the editable nodes' parameters (read-only: no token needed); a node
  that is not up or does not answer in time is left out of the reply.

From the node: ``{"type": "state", ...}`` at the update rate (:mod:`hexa_panel.live`), ``{"type": "reply",
"id": n, "ok": bool, "message": text}`` for each request, ``{"type": "parameters", "id": n, "nodes": {...}}``.

Security (:class:`Access`): bound to loopback the panel needs no token; bound to any other address every command
(an action or a parameter) needs the token, while the state stream and the parameter list do not. A request whose
Host header names another server than the panel is refused (DNS rebinding; bound to a wildcard address, 0.0.0.0
or ::, any host name is taken, and the token guards the commands), and so is a WebSocket whose Origin is not the
page's own (``http://`` + that Host: a page of another site cannot drive the robot through the operator's browser).
"""
from __future__ import annotations

import hmac
import ipaddress
import json
import math
import re
import secrets
from dataclasses import dataclass

__all__ = ["Action", "ACTIONS", "EDITABLE_NODES", "MAX_MESSAGE", "ProtocolError", "Request", "parse_request",
           "Access"]

MAX_MESSAGE = 4096   # [bytes] the longest message the page sends


@dataclass(frozen=True)
class Action:
    """A button: a service (type ``std_srvs/srv/Trigger`` unless ``transition`` names a lifecycle transition of
    the node ``service`` belongs to) and what it does.
    """

    service: str
    label: str
    transition: str = ""


ACTIONS = {
    "zero_ft": Action("/hexa_supervisor/zero_ft_sensor", "SET ZERO POINT: tare the F/T sensor"),
    "start_learning": Action("/hexa_supervisor/start_learning", "start learning"),
    "stop_learning": Action("/hexa_supervisor/stop_learning", "stop learning"),
    "reset_learning": Action("/hexa_supervisor/reset_learning", "reset learning"),
    "reset_collision": Action("/hexa_supervisor/reset_collision", "reset the latched collision"),
    "home": Action("/hexa_plant/reset", "sim: the robot back to home, at rest"),
    "run_helix": Action("/hexa_trajectory/run_helix", "run the helix of Fig. 14 from home"),
    "run_touch": Action("/hexa_trajectory/run_touch", "run the touch of Fig. 10: down, a dwell, back up"),
    "estop": Action("/hexa_bridge/estop", "hw: e-stop, every motor at 0 V, latched"),
    "estop_reset": Action("/hexa_bridge/estop_reset", "hw: release the e-stop"),
    "enable": Action("/hexa_bridge/change_state", "hw: activate the bridge (drive the motors)", "activate"),
    "disable": Action("/hexa_bridge/change_state", "hw: deactivate the bridge (0 V)", "deactivate"),
}
EDITABLE_NODES = tuple(f"/motor_{i}_pid" for i in range(1, 7)) + ("/hexa_supervisor",)
_PARAMETER_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_.]{0,99}")


class ProtocolError(ValueError):
    """A message from the page that is malformed or not allowed; the text says what and what is allowed."""


@dataclass(frozen=True)
class Request:
    op: str
    id: int
    action: str = ""
    node: str = ""
    name: str = ""
    value: float | int | bool | str | None = None
    token: str = ""

    @property
    def commands(self) -> bool:
        """True when the request moves the robot or changes a parameter (needs the token off loopback)."""
        return self.op != "list_parameters"


def parse_request(text: str | bytes) -> Request:
    """The :class:`Request` in one WebSocket message, or ProtocolError saying why it is refused."""
    if len(text) > MAX_MESSAGE:
        raise ProtocolError(f"message of {len(text)} bytes; at most {MAX_MESSAGE}")
    try:
        doc = json.loads(text)
    except (ValueError, UnicodeDecodeError) as err:
        raise ProtocolError(f"not JSON: {err}") from None
    if not isinstance(doc, dict):
        raise ProtocolError(f"a message must be a JSON object, got {type(doc).__name__}")
    rid = doc.get("id", 0)
    if not isinstance(rid, int) or isinstance(rid, bool) or not 0 <= rid < 2 ** 53:
        raise ProtocolError(f"id must be an integer in [0, 2^53), got {rid!r}")
    token = doc.get("token", "")
    if not isinstance(token, str):
        raise ProtocolError("token must be a string")
    op = doc.get("op")
    if op == "action":
        action = doc.get("action")
        if action not in ACTIONS:
            raise ProtocolError(f"unknown action {action!r}; the actions are {sorted(ACTIONS)}")
        return Request(op, rid, action=action, token=token)
    if op == "set_parameter":
        node, name, value = doc.get("node"), doc.get("name"), doc.get("value")
        if node not in EDITABLE_NODES:
            raise ProtocolError(f"node {node!r} is not editable here; the editable nodes are {list(EDITABLE_NODES)}")
        if not isinstance(name, str) or not _PARAMETER_NAME.fullmatch(name):
            raise ProtocolError(f"parameter name {name!r} is not a ROS parameter name")
        if isinstance(value, float) and not math.isfinite(value):
            raise ProtocolError(f"{name} = {value!r}: values must be finite")
        if not isinstance(value, (bool, int, float, str)) or (isinstance(value, str) and len(value) > 200):
            raise ProtocolError(f"{name} = {value!r}: a value is a number, a boolean or a string of <= 200 chars")
        return Request(op, rid, node=node, name=name, value=value, token=token)
    if op == "list_parameters":
        return Request(op, rid)
    raise ProtocolError(f"unknown op {op!r}; the ops are ['action', 'list_parameters', 'set_parameter']")


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


class Access:
    """Who may command the panel bound to ``host``:``port``: the token (``token``, or a new random one when the
    bind is not loopback and none is given; empty on loopback, where none is needed).
    """

    def __init__(self, host: str, port: int, token: str = "") -> None:
        self.host, self.port = host, port
        self.token_required = not _loopback(host)
        self.token = (token or secrets.token_urlsafe(16)) if self.token_required else token
        names = {host} | ({"127.0.0.1", "localhost", "[::1]"} if _loopback(host) else set())
        # None: a wildcard bind, reached under any name
        self.hosts = None if host in ("0.0.0.0", "::") else {f"{name}:{port}" for name in names}

    def check_host(self, host_header: str | None) -> str | None:
        """None when the Host header names this panel, else the reason the request is refused."""
        if not host_header or (self.hosts is not None and host_header not in self.hosts):
            return f"Host {host_header!r} is not this panel ({sorted(self.hosts or ['any'])})"
        return None

    def check_origin(self, origin: str | None, host_header: str | None) -> str | None:
        """None when a WebSocket's Origin is the page this panel served under ``host_header``, else the reason it
        is refused.
        """
        if origin != f"http://{host_header}":
            return f"Origin {origin!r} is not this panel's page (http://{host_header})"
        return None

    def check_command(self, request: Request) -> str | None:
        """None when ``request`` may run, else the reason it is refused."""
        if not request.commands or not self.token_required:
            return None
        if not hmac.compare_digest(request.token.encode(), self.token.encode()):
            return (f"refused: {request.op} needs the panel's token (printed at start-up, or its 'token' parameter) "
                    f"when it is bound to {self.host}")
        return None
