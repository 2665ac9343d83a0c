"""``hexa param list|get|set|dump|describe|load NODE``: another node's parameters through the standard
rcl_interfaces services.

The same services serve ``ros2 param``, so both tools see and change the same values; a node refuses a set
with a reason (a range descriptor, a validation callback) and that reason is printed.
"""
from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterDescriptor, ParameterType, ParameterValue
from rclpy.parameter import Parameter, get_parameter_value, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.task import Future

from ._ros import DISCOVERY_TIMEOUT, RosSession, absolute_name, call, cli_errors, discovery_timeout_option, ros_session

__all__ = ["ParamClient", "parse_parameter_value", "describe_value", "describe_descriptor", "params_file_dict",
           "params_file_values", "register"]

_DESCRIBED_TYPES = {ParameterType.PARAMETER_BOOL: "boolean", ParameterType.PARAMETER_INTEGER: "integer",
                    ParameterType.PARAMETER_DOUBLE: "double", ParameterType.PARAMETER_STRING: "string",
                    ParameterType.PARAMETER_BYTE_ARRAY: "byte array",
                    ParameterType.PARAMETER_BOOL_ARRAY: "boolean array",
                    ParameterType.PARAMETER_INTEGER_ARRAY: "integer array",
                    ParameterType.PARAMETER_DOUBLE_ARRAY: "double array",
                    ParameterType.PARAMETER_STRING_ARRAY: "string array"}
_TYPE_NAMES = {ParameterType.PARAMETER_BOOL: "Boolean", ParameterType.PARAMETER_INTEGER: "Integer",
               ParameterType.PARAMETER_DOUBLE: "Double", ParameterType.PARAMETER_STRING: "String",
               ParameterType.PARAMETER_BYTE_ARRAY: "Byte", ParameterType.PARAMETER_BOOL_ARRAY: "Boolean",
               ParameterType.PARAMETER_INTEGER_ARRAY: "Integer", ParameterType.PARAMETER_DOUBLE_ARRAY: "Double",
               ParameterType.PARAMETER_STRING_ARRAY: "String"}


def parse_parameter_value(text: str) -> ParameterValue:
    """A command-line value as ``ros2 param set`` reads it: YAML bool, int, float, str or a list of one of those.

    Anything else (a mapping, a mixed list, text that is not YAML) is sent as the string itself.

    >>> parse_parameter_value("1.5").double_value, parse_parameter_value("[1, 2]").integer_array_value.tolist()
    (1.5, [1, 2])
    """
    try:
        return get_parameter_value(text)
    except yaml.YAMLError:
        return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=text)


def describe_value(value: ParameterValue) -> str:
    """``Double value is: 1.5`` (``... values are: [...]`` for arrays), as ``ros2 param get`` prints it."""
    python = parameter_value_to_python(value)
    if python is None:
        return "Parameter not set."
    if isinstance(python, list):
        return f"{_TYPE_NAMES[value.type]} values are: {python}"
    return f"{_TYPE_NAMES[value.type]} value is: {python}"


def params_file_dict(node_name: str, values: dict[str, Any]) -> dict[str, Any]:
    """``{node_name: {ros__parameters: {...}}}``, dotted names nested (``a.b`` -> ``a: {b: ...}``), sorted.

    This is the ``--params-file`` structure that ``ros2 param dump`` writes.

    >>> params_file_dict("/n", {"pid.kp": 2.0, "rate": 100})
    {'/n': {'ros__parameters': {'pid': {'kp': 2.0}, 'rate': 100}}}
    """
    tree: dict[str, Any] = {}
    for name in sorted(values):
        *groups, leaf = name.split(".")
        branch = tree
        for group in groups:
            branch = branch.setdefault(group, {})
        branch[leaf] = values[name]
    return {node_name: {"ros__parameters": tree}}


class ParamClient:
    """The parameter services of one remote node, called from a :class:`~._ros.RosSession`.

    Parameters
    ----------
    session : RosSession
        The calling session; its executor is spun while waiting for answers.
    node_name : str
        The remote node, with or without the leading slash, namespace included (``/ns/node``).
    timeout : float
        Longest wait for the node's services to be discovered [s].

    Raises
    ------
    LookupError
        If the node's parameter services do not appear within ``timeout``; the message lists the known nodes.
    """

    def __init__(self, session: RosSession, node_name: str, timeout: float = DISCOVERY_TIMEOUT) -> None:
        self.session = session
        self.node_name = absolute_name(node_name)
        self._client = AsyncParameterClient(session.node, self.node_name)
        if not session.spin_until(self._client.services_are_ready, timeout):
            nodes = sorted({ns.rstrip("/") + "/" + name for name, ns in session.node.get_node_names_and_namespaces()}
                           - {session.node.get_fully_qualified_name()})
            where = "it has no parameter services" if self.node_name in nodes else "no such node"
            raise LookupError(f"node {self.node_name} not found within {timeout:g} s: {where} "
                              f"(known nodes: {', '.join(nodes) or 'none'})")

    def _call(self, request: Callable[[], Future], service: str) -> Any:
        """The first response to ``request()``, sent again while unanswered (:func:`~._ros.call`)."""
        return call(self.session, request, f"{self.node_name}/{service}")

    def names(self) -> list[str]:
        """The names of all the node's parameters, sorted."""
        result = self._call(self._client.list_parameters, "list_parameters")
        return sorted(result.result.names)

    def get(self, names: list[str]) -> list[ParameterValue]:
        """The values of ``names``, in order.

        Raises
        ------
        LookupError
            If one of the names is not a declared parameter of the node.
        """
        result = self._call(lambda: self._client.get_parameters(names), "get_parameters")
        values = list(result.values)
        missing = [n for n, v in zip(names, values, strict=False) if v.type == ParameterType.PARAMETER_NOT_SET]
        if len(values) != len(names) or missing:
            unknown = missing or names
            raise LookupError(f"{self.node_name} has no parameter {', '.join(unknown)} (see hexa param list "
                              f"{self.node_name})")
        return values

    def describe(self, names: list[str]) -> list[ParameterDescriptor]:
        """The descriptors of ``names``, in order (LookupError for a name the node has not declared)."""
        self.get(names)
        result = self._call(lambda: self._client.describe_parameters(names), "describe_parameters")
        return list(result.descriptors)

    def set(self, name: str, value: ParameterValue) -> tuple[bool, str]:
        """Ask the node to set one parameter; return (successful, reason the node gave)."""
        result = self._call(lambda: self._client.set_parameters([ParameterMsg(name=name, value=value)]),
                            "set_parameters")
        return result.results[0].successful, result.results[0].reason

    def dump(self) -> dict[str, Any]:
        """All parameters in the ``--params-file`` structure (see :func:`params_file_dict`)."""
        names = self.names()
        values = {n: parameter_value_to_python(v) for n, v in zip(names, self.get(names), strict=True)}
        return params_file_dict(self.node_name, values)


@cli_errors("param list")
def _list(args: argparse.Namespace) -> int:
    with ros_session() as session:
        for name in ParamClient(session, args.node, args.timeout).names():
            print(f"  {name}")
    return 0


@cli_errors("param get")
def _get(args: argparse.Namespace) -> int:
    with ros_session() as session:
        (value,) = ParamClient(session, args.node, args.timeout).get([args.name])
    print(describe_value(value))
    return 0


@cli_errors("param set")
def _set(args: argparse.Namespace) -> int:
    with ros_session() as session:
        ok, reason = ParamClient(session, args.node, args.timeout).set(args.name, parse_parameter_value(args.value))
    if not ok:
        print(f"Set parameter failed: {reason}", file=sys.stderr)
        return 1
    print("Set parameter successful")
    return 0


def describe_descriptor(desc: ParameterDescriptor) -> str:
    """A descriptor as ``ros2 param describe`` prints it."""
    lines = [f"Parameter name: {desc.name}", f"  Type: {_DESCRIBED_TYPES.get(desc.type, 'not set')}"]
    if desc.description:
        lines.append(f"  Description: {desc.description}")
    constraints = ["    Read only"] if desc.read_only else []
    for bounds in (*desc.floating_point_range, *desc.integer_range):
        constraints += [f"    Min value: {bounds.from_value}", f"    Max value: {bounds.to_value}",
                        f"    Step: {bounds.step}"]
    if desc.additional_constraints:
        constraints.append(f"    Additional constraints: {desc.additional_constraints}")
    return "\n".join(lines + (["  Constraints:"] + constraints if constraints else []))


def params_file_values(path: Path, node_name: str) -> dict[str, Any]:
    """``{name: value}`` that a ``--params-file`` YAML gives ``node_name`` (its own section, ``/**`` and the
    node's name without the slash, as ``ros2 param load`` reads them; nested groups become dotted names).

    Raises
    ------
    ValueError
        If the file is not such a YAML file or has nothing for the node.
    """
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"cannot read the parameters file {path}: {exc}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: a parameters file maps node names to {{ros__parameters: ...}}")

    def flat(tree: dict, prefix: str = "") -> dict[str, Any]:
        out = {}
        for key, value in tree.items():
            out |= flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {f"{prefix}{key}": value}
        return out

    values: dict[str, Any] = {}
    for key in ("/**", node_name.lstrip("/"), node_name):
        section = doc.get(key)
        if isinstance(section, dict) and isinstance(section.get("ros__parameters"), dict):
            values |= flat(section["ros__parameters"])
    if not values:
        raise ValueError(f"{path} has no ros__parameters for {node_name} (sections: {', '.join(map(str, doc))})")
    return values


@cli_errors("param describe")
def _describe(args: argparse.Namespace) -> int:
    with ros_session() as session:
        descriptors = ParamClient(session, args.node, args.timeout).describe(args.names)
    print("\n".join(describe_descriptor(d) for d in descriptors))
    return 0


@cli_errors("param load")
def _load(args: argparse.Namespace) -> int:
    failed = 0
    with ros_session() as session:
        client = ParamClient(session, args.node, args.timeout)
        for name, value in params_file_values(args.file, client.node_name).items():
            ok, reason = client.set(name, Parameter(name, value=value).to_parameter_msg().value)
            print(f"Set parameter {name} successful" if ok else f"Set parameter {name} failed: {reason}")
            failed += not ok
    return 1 if failed else 0


@cli_errors("param dump")
def _dump(args: argparse.Namespace) -> int:
    with ros_session() as session:
        dump = ParamClient(session, args.node, args.timeout).dump()
    print(yaml.safe_dump(dump, sort_keys=False, default_flow_style=False), end="")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``param`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("param", help="list, get, set, dump, describe or load a node's parameters")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")
    for verb, handler, helptext in (("list", _list, "print the names of a node's parameters"),
                                    ("get", _get, "print a parameter's type and value"),
                                    ("set", _set, "set a parameter; the node may refuse with a reason"),
                                    ("dump", _dump, "print all parameters as a --params-file YAML")):
        p = verbs.add_parser(verb, help=helptext)
        p.add_argument("node", help="node name, e.g. /motor_1_pid or motor_1_pid or /ns/node")
        if verb in ("get", "set"):
            p.add_argument("name", help="parameter name")
        if verb == "set":
            p.add_argument("value", help="value as YAML: 1.5, 3, true, text, [1.0, 2.0]")
        discovery_timeout_option(p, "node")
        p.set_defaults(func=handler)
    p = verbs.add_parser("describe", help="print parameters' types, descriptions and constraints")
    p.add_argument("node", help="node name, e.g. /motor_1_pid")
    p.add_argument("names", nargs="+", help="parameter names")
    discovery_timeout_option(p, "node")
    p.set_defaults(func=_describe)
    p = verbs.add_parser("load", help="set a node's parameters from a --params-file YAML (as ros2 param load)")
    p.add_argument("node", help="node name, e.g. /motor_1_pid")
    p.add_argument("file", type=Path, help="parameters file: {node: {ros__parameters: {...}}}, /** for any node")
    discovery_timeout_option(p, "node")
    p.set_defaults(func=_load)
