"""A wall-clock test that fails on a host slower than it can judge says so first (tests/conftest.py's
pytest_runtest_makereport), with the host's speed and what the test needs; on a fast enough host the failure is
left as it is.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

CASE = '''
import pytest

@pytest.mark.wallclock(host_ms={need})
def test_a_timing_miss():
    assert 0.3 <= 0.1, "late"
'''


def run(tmp_path: Path, need: float) -> str:
    shutil.copy(Path(__file__).with_name("conftest.py"), tmp_path / "conftest.py")
    (tmp_path / "pytest.ini").write_text("[pytest]\nmarkers =\n    wallclock: judges wall time\n    graph: a graph\n"
                                         "    lockstep: lockstep\n")
    (tmp_path / "test_case.py").write_text(CASE.format(need=need))
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:xdist", "-p", "no:cacheprovider",
                           str(tmp_path / "test_case.py")], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert done.returncode == 1, done.stdout + done.stderr
    return done.stdout


def test_a_host_slower_than_the_test_needs_is_named_as_the_reason(tmp_path):
    out = run(tmp_path, 0.001)   # no host is that fast
    assert "HOST TOO SLOW to judge this wall-clock test" in out and "needs at most 0 ms" in out, out
    assert "late" in out   # and what failed, after it


def test_on_a_fast_enough_host_the_failure_is_the_tests_own(tmp_path):
    out = run(tmp_path, 1e6)
    assert "HOST TOO SLOW" not in out and "late" in out, out
