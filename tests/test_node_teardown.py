"""A node process's teardown that stalls is made visible (hexa_msgs_py.node.teardown): past TEARDOWN_LIMIT every
thread's stack is dumped on stderr, naming the call that hangs, and the process still ends once it returns.
"""
from __future__ import annotations

import subprocess
import sys

from hexa_msgs_py.node import TEARDOWN_STALL

SCRIPT = """
import time
from hexa_msgs_py.node import teardown

class SlowExecutor:
    def shutdown(self):
        time.sleep(1.5)   # a teardown step that takes longer than the limit

teardown(SlowExecutor(), [], limit=0.3)
print("returned")
"""


def test_a_stalled_teardown_dumps_where_it_hangs():
    done = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=30)
    assert done.returncode == 0, done.stderr
    assert TEARDOWN_STALL in done.stderr and "in shutdown" in done.stderr, done.stderr
    assert "returned" in done.stdout
