"""A node process's teardown is bounded (hexa_msgs_py.node.teardown): one that stalls past TEARDOWN_LIMIT dumps every
thread's stack on stderr, naming the call that hangs, and ends the process at once with TEARDOWN_EXIT; one that does
not stall returns. (docs/graph.md: "Teardown of a node is bounded".)
"""
from __future__ import annotations

import subprocess
import sys
import time

from hexa_msgs_py.node import TEARDOWN_EXIT, TEARDOWN_STALL

SCRIPT = """
import time
from hexa_msgs_py.node import teardown

class Executor:
    def shutdown(self):
        time.sleep({sleep})   # a teardown step that hangs (60 s: for ever, as rclpy's did) or not
        print("shut down")

class Node:
    def destroy_node(self):
        print("destroyed")

teardown(Executor(), [Node()], limit=0.3)
print("returned")
"""


def run(sleep: float) -> tuple[subprocess.CompletedProcess, float]:
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-c", SCRIPT.format(sleep=sleep)], capture_output=True, text=True,
                          timeout=30)
    return done, time.monotonic() - start


def test_a_teardown_that_hangs_dumps_where_and_ends_the_process_at_the_limit():
    done, took = run(60.0)
    assert done.returncode == TEARDOWN_EXIT, (done.returncode, done.stderr)
    assert TEARDOWN_STALL in done.stderr and "in shutdown" in done.stderr, done.stderr
    assert "returned" not in done.stdout and "destroyed" not in done.stdout
    # the limit (0.3 s) plus the interpreter's start (about 0.5 s here, ~3 s on a loaded host): never the 60 s
    assert took < 10.0, took


def test_a_teardown_within_the_limit_runs_to_its_end_and_returns():
    done, _ = run(0.0)
    assert done.returncode == 0, done.stderr
    assert TEARDOWN_STALL not in done.stderr
    assert done.stdout.splitlines() == ["shut down", "destroyed", "returned"], done.stdout
