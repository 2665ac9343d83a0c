"""Parameter specifications for the core's parameter dataclasses (no rclpy here).

A field declared with :func:`spec` carries its description, bounds and whether it may change at run time;
:mod:`hexa_msgs_py.params` turns the same metadata into ROS 2 ``ParameterDescriptor`` s and validates set
requests, so every range is written once, beside the dataclass it belongs to.

>>> from dataclasses import dataclass
>>> @dataclass
... class Gains:
...     kp: float = spec(1.0, "proportional gain [V/rad]", low=0.0, high=100.0)
>>> check(Gains, "kp", -1.0)
'kp = -1.0 is outside the allowed range [0.0, 100.0] (proportional gain [V/rad])'
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

__all__ = ["spec", "specs", "check", "coerce", "from_values", "to_values"]


def spec(default: Any, description: str, *, low: float | None = None, high: float | None = None,
         choices: tuple | None = None, read_only: bool = False) -> Any:
    """A dataclass field with parameter metadata (bounds inclusive)."""
    meta = {"description": description, "low": low, "high": high, "choices": choices, "read_only": read_only}
    return dataclasses.field(default=default, metadata={"hexa": meta})


def specs(cls) -> dict[str, dict]:
    """``{name: metadata}`` with ``default`` and ``type`` added, for every :func:`spec` field of ``cls``."""
    out = {}
    for f in dataclasses.fields(cls):
        if "hexa" in f.metadata:
            out[f.name] = dict(f.metadata["hexa"], default=f.default, type=type(f.default))
    return out


def check(cls, name: str, value: Any) -> str | None:
    """None when ``value`` is allowed for field ``name`` of ``cls``, else the reason it is not."""
    return coerce(cls, name, value)[1]


def coerce(cls, name: str, value: Any) -> tuple[Any, str | None]:
    """(value in the field's type, None) when allowed, else (None, the reason it is not).

    An int is accepted for a float field; any sequence of numbers for a tuple field (ROS arrays).
    """
    meta = specs(cls).get(name)
    if meta is None:
        return None, f"{name} is not a parameter of {cls.__name__}"
    kind = meta["type"]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if kind is tuple and not isinstance(value, (str, bytes)) and hasattr(value, "__len__"):
        try:
            value = tuple(float(v) for v in value)
        except (TypeError, ValueError):
            return None, f"{name} must be a list of numbers, got {value!r}"
        if not all(math.isfinite(v) for v in value):
            return None, f"{name} holds a non-finite value: {list(value)}"
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        return None, f"{name} must be {kind.__name__}, got {type(value).__name__} {value!r}"
    if kind is float and not math.isfinite(value):
        return None, f"{name} = {value} is not finite ({meta['description']})"
    low, high = meta["low"], meta["high"]
    if (low is not None and value < low) or (high is not None and value > high):
        return None, f"{name} = {value!r} is outside the allowed range [{low}, {high}] ({meta['description']})"
    if meta["choices"] is not None and value not in meta["choices"]:
        return None, f"{name} = {value!r} is not one of {list(meta['choices'])} ({meta['description']})"
    return value, None


def from_values(cls, values: dict[str, Any] | None = None, defaults: dict[str, Any] | None = None):
    """An instance of ``cls`` from parameter ``values`` (e.g. a graph's params file entry), falling back to
    ``defaults`` and then to the fields' own defaults, each value checked as a set request would be (ValueError
    with the reason). Keys that are no field of ``cls`` are ignored (a node declares several parameter sets).
    """
    fields = {}
    for name, meta in specs(cls).items():
        value = (values or {}).get(name, (defaults or {}).get(name, meta["default"]))
        value, reason = coerce(cls, name, value)
        if reason is not None:
            raise ValueError(reason)
        fields[name] = value
    return cls(**fields)


def to_values(instance) -> dict[str, Any]:
    """The parameter values of a :func:`spec` dataclass ``instance`` ({name: value}; tuples as lists, as a params
    file holds them): what :func:`from_values` turns back into an equal instance.
    """
    return {name: list(v) if isinstance(v := getattr(instance, name), tuple) else v for name in specs(type(instance))}
