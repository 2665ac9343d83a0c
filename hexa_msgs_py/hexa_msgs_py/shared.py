"""Subscriptions shared by the nodes of one process: one subscription per topic and QoS, each message handed to
every node's callback in turn.

A container's six motor PIDs read the same /joint_states and /joint_reference: with a subscription each, the
process takes, deserializes and dispatches every message six times (1200 /joint_states deliveries a second at
200 Hz); shared, once. Off by default: :func:`enable` turns it on for the process, which hexa_cli.container does,
whose nodes are built together and destroyed together (a node of a container never respawns alone:
hexa_cli.graph). A node built alone, or beside others in a test, subscribes as usual.

The callbacks get the same message object: they must not change it. They run in the order the nodes subscribed,
on the executor's thread, as one callback; an exception in one ends the spin as it would alone.
"""
from __future__ import annotations

from collections.abc import Callable

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription

__all__ = ["enable", "subscribe"]

_enabled = False
_shared: dict[tuple, tuple[Subscription, list[Callable]]] = {}


def enable() -> None:
    """Share the subscriptions that :func:`subscribe` makes from now on, in this process."""
    global _enabled
    _enabled = True


def _qos_key(profile: QoSProfile) -> tuple:
    return (profile.history, profile.depth, profile.reliability, profile.durability, profile.deadline.nanoseconds,
            profile.lifespan.nanoseconds, profile.liveliness, profile.liveliness_lease_duration.nanoseconds)


def subscribe(node: Node, msg_type, topic: str, callback: Callable, qos_profile: QoSProfile) -> Subscription:
    """``node.create_subscription(msg_type, topic, callback, qos_profile)``, or, once :func:`enable` was called,
    ``callback`` added to the process's subscription of the same resolved topic, type and QoS (made on the first
    node that asked). Returns the subscription that delivers to ``callback``.
    """
    if not _enabled:
        return node.create_subscription(msg_type, topic, callback, qos_profile)
    key = (id(node.context), node.resolve_topic_name(topic), msg_type, _qos_key(qos_profile))
    if key not in _shared:
        callbacks: list[Callable] = []

        def deliver(msg) -> None:
            for each in callbacks:
                each(msg)

        _shared[key] = (node.create_subscription(msg_type, topic, deliver, qos_profile), callbacks)
    subscription, callbacks = _shared[key]
    callbacks.append(callback)
    return subscription
