"""hexa_msgs_py.stop: a signal before the node exists ends the process at once with exit code 0; once the node is
being built it is a request, recorded for the runner; restore() puts Python's handler back.
"""
from __future__ import annotations

import subprocess
import sys

PRELUDE = "import os, signal, time\nfrom hexa_msgs_py import stop\n"


def python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", PRELUDE + code], capture_output=True, text=True, timeout=30)


def test_a_signal_during_the_imports_ends_the_process_cleanly():
    done = python("stop.install(immediate=True)\nprint('importing', flush=True)\n"
                  "os.kill(os.getpid(), signal.SIGINT)\ntime.sleep(10)\nprint('not reached')")
    assert (done.returncode, done.stdout, done.stderr) == (0, "importing\n", "")


def test_once_the_node_is_built_a_signal_is_recorded_and_restore_puts_pythons_handler_back():
    done = python("stop.install(immediate=True)\nstop.install()\nos.kill(os.getpid(), signal.SIGTERM)\n"
                  "time.sleep(0.1)\nprint(stop.requested())\nstop.restore()\n"
                  "print(stop.requested(), signal.getsignal(signal.SIGINT) is signal.default_int_handler)")
    assert (done.returncode, done.stdout, done.stderr) == (0, "True\nFalse True\n", "")
