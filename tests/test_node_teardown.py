"""A node process's teardown is bounded (hexa_msgs_py.node.teardown): a stuck rclpy/DDS teardown does not keep a
stopped node alive past hexa launch's SIGINT grace, and the step that hung is named.
"""
from __future__ import annotations

import subprocess
import sys
import time

SCRIPT = """
import time
from hexa_msgs_py.node import teardown

class StuckExecutor:
    def shutdown(self):
        time.sleep(30.0)   # a teardown that never returns in time

teardown(StuckExecutor(), [], limit=0.5)
print("not reached")
"""


def test_a_stuck_teardown_ends_the_process_and_says_where():
    t0 = time.monotonic()
    done = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=20)
    elapsed = time.monotonic() - t0
    assert done.returncode == 0, done.stderr
    assert "teardown stuck in the executor's shutdown for 0.5 s" in done.stderr
    assert "not reached" not in done.stdout
    assert elapsed < 10.0   # the 30 s shutdown was cut short (interpreter start-up included)
