"""hexa_msgs_py.params on a real rclpy node: parameters declared from spec dataclasses, set requests validated,
and a request that any binding refuses changes nothing in any binding.
"""
from __future__ import annotations

import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter

from hexa_control.pid import PidParams
from hexa_control.position_loop import LoopParams
from hexa_msgs_py.params import declare


def test_a_refused_request_changes_no_binding():
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = Node("hexa_params_test", context=context)
        seen = []
        pid = declare(node, PidParams, {"kp": 10.0}, on_change=seen.append)
        loop = declare(node, LoopParams, on_change=seen.append)
        results = node.set_parameters_atomically([Parameter("kp", value=20.0), Parameter("mode", value="normal")])
        assert not results.successful and "not one of" in results.reason
        assert pid.value.kp == 10.0 and loop.value.mode == "continuous" and seen == []
        results = node.set_parameters_atomically([Parameter("kp", value=20.0), Parameter("mode", value="double_loop")])
        assert results.successful, results.reason
        assert pid.value.kp == 20.0 and loop.value.mode == "double_loop" and len(seen) == 2
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
