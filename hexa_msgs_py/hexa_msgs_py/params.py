"""ROS 2 parameters from :mod:`hexa_msgs_py.spec` dataclasses: declared with descriptors, validated on set."""
from __future__ import annotations

import dataclasses
import weakref
from collections.abc import Callable
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node

from .spec import coerce, from_values, specs

__all__ = ["declare", "bindings", "ParameterBinding"]

_BINDINGS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()   # node -> its ParameterBindings


def _descriptor(name: str, meta: dict) -> ParameterDescriptor:
    desc = ParameterDescriptor(name=name, description=meta["description"], read_only=meta["read_only"])
    if meta["choices"] is not None:
        desc.additional_constraints = f"one of {list(meta['choices'])}"
    low, high = meta["low"], meta["high"]
    if meta["type"] is float:
        desc.dynamic_typing = True   # an integer (`-p rate:=0`, as ros2 launch arguments give) is taken as a float
    if meta["type"] is float and low is not None and high is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]
    elif meta["type"] is int and low is not None and high is not None:
        desc.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
    return desc


class ParameterBinding:
    """Keeps a parameter dataclass instance in sync with a node's parameters.

    Every :func:`~hexa_msgs_py.spec.spec` field of ``cls`` is declared on ``node`` (defaults from the
    dataclass, overridden by ``defaults`` and then by the node's --ros-args). A set request is checked field
    by field; if one value is refused, nothing changes and the reason is returned to the caller (what
    ``ros2 param set`` prints). Accepted values replace :attr:`value` and ``on_change(new)`` is called only after
    the whole request succeeded (a post-set callback), so a request that another binding of the node refuses
    changes nothing here either.
    """

    def __init__(self, node: Node, cls, defaults: dict[str, Any] | None = None,
                 on_change: Callable[[Any], None] | None = None,
                 check: Callable[[Any], str | None] | None = None) -> None:
        self.cls = cls
        self._on_change = on_change
        self._check = check   # a new value against the node's other state: the reason to refuse it, or None
        # the node's defaults, before its --ros-args: the dataclass's, or the node's own (``defaults``)
        self.defaults = {name: (defaults or {}).get(name, meta["default"]) for name, meta in specs(cls).items()}
        declared = {}
        for name, meta in specs(cls).items():
            default = self.defaults[name]
            if isinstance(default, tuple):
                default = list(default)
            declared[name] = node.declare_parameter(name, default, _descriptor(name, meta)).value
        try:
            self.value = from_values(cls, declared)
        except ValueError as err:
            raise ValueError(f"{node.get_name()}: {err}") from err
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._post_set)
        _BINDINGS.setdefault(node, []).append(self)

    def _updated(self, params):
        """(the new value or None when no field of ours is set, None or the reason it is refused)."""
        updates = {}
        for p in params:
            if p.name not in specs(self.cls):
                continue
            value, reason = coerce(self.cls, p.name, p.value)
            if reason is not None:
                return None, reason
            updates[p.name] = value
        if not updates:
            return None, None
        try:
            new = dataclasses.replace(self.value, **updates)
        except ValueError as exc:  # the dataclass's own cross-field validation
            return None, str(exc)
        reason = None if self._check is None else self._check(new)
        return (None, reason) if reason else (new, None)

    def _on_set(self, params) -> SetParametersResult:
        _, reason = self._updated(params)
        return SetParametersResult(successful=reason is None, reason=reason or "")

    def _post_set(self, params) -> None:
        new, _ = self._updated(params)
        if new is not None:
            self.value = new
            if self._on_change is not None:
                self._on_change(new)


def bindings(node: Node) -> list[ParameterBinding]:
    """The parameter dataclasses ``node`` declared, in order (for the interface reference)."""
    return list(_BINDINGS.get(node, []))


def declare(node: Node, cls, defaults: dict[str, Any] | None = None,
            on_change: Callable[[Any], None] | None = None,
            check: Callable[[Any], str | None] | None = None) -> ParameterBinding:
    """Shorthand for :class:`ParameterBinding`."""
    return ParameterBinding(node, cls, defaults, on_change, check)
