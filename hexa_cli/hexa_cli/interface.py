"""``hexa interface show TYPE``: a message's or service's fields in .msg syntax, as ``ros2 interface show``.

Built from the installed Python types (their rosidl field types), so it works without the .msg files: the
fields, nested messages' fields indented by a tab, a service's request and response around ``---``, constants
as comments (the Python types keep their values, not their declared types).
"""
from __future__ import annotations

import argparse
import importlib

from rosidl_parser.definition import (
    AbstractSequence,
    AbstractString,
    AbstractWString,
    Array,
    BasicType,
    BoundedSequence,
    BoundedString,
    BoundedWString,
    NamespacedType,
)

from ._ros import cli_errors, import_interface

__all__ = ["definition", "register"]

_BASIC = {"double": "float64", "float": "float32", "boolean": "bool", "octet": "byte", "char": "char"}


def _type(slot) -> str:
    if isinstance(slot, BasicType):
        return _BASIC.get(slot.typename, slot.typename)
    if isinstance(slot, NamespacedType):
        return f"{slot.namespaces[0]}/{slot.name}"
    if isinstance(slot, (AbstractString, AbstractWString)):
        kind = "wstring" if isinstance(slot, AbstractWString) else "string"
        bounded = isinstance(slot, (BoundedString, BoundedWString))
        return f"{kind}<={slot.maximum_size}" if bounded else kind
    if isinstance(slot, Array):
        return f"{_type(slot.value_type)}[{slot.size}]"
    if isinstance(slot, BoundedSequence):
        return f"{_type(slot.value_type)}[<={slot.maximum_size}]"
    if isinstance(slot, AbstractSequence):
        return f"{_type(slot.value_type)}[]"
    raise ValueError(f"unknown field type {slot!r}")


def _message_lines(cls, indent: str = "") -> list[str]:
    meta = type(cls)
    constants = getattr(meta, f"_{meta.__name__}__constants", {})
    lines = [f"{indent}# constant {name} = {value!r}" for name, value in constants.items()]
    for name, slot in zip(cls.get_fields_and_field_types(), cls.SLOT_TYPES, strict=True):
        lines.append(f"{indent}{_type(slot)} {name}")
        inner = slot.value_type if isinstance(slot, (Array, AbstractSequence)) else slot
        if isinstance(inner, NamespacedType):
            nested = getattr(importlib.import_module(".".join(inner.namespaces)), inner.name)
            lines += _message_lines(nested, indent + "\t")
    return lines


def definition(type_name: str) -> str:
    """The fields of ``type_name`` (``pkg/msg/Name`` or ``pkg/srv/Name``) in .msg syntax."""
    cls = import_interface(type_name)
    if hasattr(cls, "Request"):
        return "\n".join(_message_lines(cls.Request) + ["---"] + _message_lines(cls.Response))
    return "\n".join(_message_lines(cls))


@cli_errors("interface show")
def _show(args: argparse.Namespace) -> int:
    print(definition(args.type))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``interface`` and its sub-commands to the ``hexa`` parser."""
    parser = subparsers.add_parser("interface", help="show a message's or service's definition")
    verbs = parser.add_subparsers(dest="verb", required=True, metavar="verb")
    p = verbs.add_parser("show", help="print the fields of a message or service type")
    p.add_argument("type", help="e.g. sensor_msgs/msg/JointState or std_srvs/srv/Trigger")
    p.set_defaults(func=_show)
