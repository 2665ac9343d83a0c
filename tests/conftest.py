"""Shared fixtures. rclpy needs a log directory even where HOME is unset (CI)."""
from __future__ import annotations

import hashlib
import os
import random
import tempfile
import time

import pytest
from hypothesis import HealthCheck, settings

os.environ.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="hexa_ros_log_"))
# Integration tests start real nodes: one random domain per test session, discovery on this machine only, so
# parallel runs do not hear each other. Set before any rclpy.init (node processes inherit it). Under pytest-xdist
# each worker (gw0, gw1, ...) takes the next domain after the run's own (drawn from the run's shared id)
worker = os.environ.get("PYTEST_XDIST_WORKER")
if worker:
    base = int(hashlib.sha256(os.environ["PYTEST_XDIST_TESTRUNUID"].encode()).hexdigest(), 16) % 90 + 1
    os.environ["ROS_DOMAIN_ID"] = str(base + int(worker.removeprefix("gw")))
else:
    os.environ["ROS_DOMAIN_ID"] = str(random.SystemRandom().randint(1, 100))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"

settings.register_profile("hexa", deadline=None, suppress_health_check=[HealthCheck.too_slow],
                          derandomize=True, max_examples=300)
settings.load_profile("hexa")
_SPEED = pytest.StashKey[float]()


# [ms] the host speed (host_speed(): a pure-Python reference loop, measured at a failure, after the test's call:
# its graph stopped, so the host's own speed and whatever else loads it) the wall-clock tests' bounds were judged
# on: the slowest idle figure where they passed, 16-18 ms on the 2-core AMD EPYC VM (7.8-10 ms on this machine
# kind; docs/testing.md). A test that needs a faster host says so: ``@pytest.mark.wallclock(host_ms=...)``.
WALLCLOCK_HOST_MS = 20.0


def pytest_collection_modifyitems(items):
    """A graph test runs on the wall clock (``wallclock``: the serial pass of ``make test``) unless it is marked
    ``lockstep``: simulated time, whose figures do not depend on the host's speed.
    """
    for item in items:
        if item.get_closest_marker("graph") is not None and item.get_closest_marker("lockstep") is None \
                and item.get_closest_marker("wallclock") is None:
            item.add_marker(pytest.mark.wallclock)


@pytest.fixture(scope="session")
def geometry():
    from hexa_description import load_geometry

    return load_geometry()


@pytest.fixture(scope="session")
def kin(geometry):
    from hexa_kinematics import HexaKinematics

    return HexaKinematics(geometry)


@pytest.fixture
def hexa(capsys):
    """``hexa(*argv) -> (exit code, stdout, stderr)``: the ``hexa`` command run in this process, as from a shell."""
    from hexa_cli.main import main

    def run(*argv: str) -> tuple[int, str, str]:
        capsys.readouterr()
        code = main(list(argv))
        out, err = capsys.readouterr()
        return code, out, err
    return run


def cpu_times() -> tuple[float, float, float]:
    """(steal, busy, all) of this machine's CPU time since boot [s, summed over the cores], from /proc/stat: the
    time a hypervisor gave the VM's cores to another guest while they had work, the time they ran work (user, nice,
    system, irq, softirq), and the total.
    """
    with open("/proc/stat") as f:
        fields = [float(v) / os.sysconf("SC_CLK_TCK") for v in f.readline().split()[1:]]
    return fields[7], fields[0] + fields[1] + fields[2] + fields[5] + fields[6], sum(fields[:8])


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    """What a test that launches a graph cost the machine: the CPU it used [core-s] and the share of the CPU that the
    hypervisor took (steal) meanwhile. A graph on the wall clock needs most of the two cores, and a report of it is
    judged beside these figures. Printed with the test's report and listed at the end of the session.
    """
    if item.get_closest_marker("graph") is None:
        yield
        return
    steal0, busy0, all0 = cpu_times()
    yield
    steal1, busy1, all1 = cpu_times()
    share = (steal1 - steal0) / max(all1 - all0, 1e-9)
    item.user_properties += [("cpu_steal", share), ("cpu_used", busy1 - busy0)]
    item.add_report_section("call", "host", f"the machine ran {busy1 - busy0:.0f} core-s of work, and the hypervisor "
                                            f"took {100 * share:.0f} % of the CPU (steal) meanwhile")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A wall-clock test that failed on a host slower than it can judge (host_speed() now, the load included,
    above what it needs) fails with that reason first, not with a bare timing miss.
    """
    outcome = yield
    report = outcome.get_result()
    marker = item.get_closest_marker("wallclock")
    if marker is None or report.when != "call" or not report.failed:
        return
    need = marker.kwargs.get("host_ms", WALLCLOCK_HOST_MS)
    now = host_speed(3)
    if now > need:
        report.longrepr = (f"HOST TOO SLOW to judge this wall-clock test: the reference loop took {now:.1f} ms at the "
                           f"failure, the test needs at most {need:.0f} ms (tests/conftest.py, docs/testing.md); what "
                           f"failed:\n{report.longrepr}")


def host_speed(runs: int = 10) -> float:
    """A fixed pure-Python workload's best time of ``runs`` [ms]: a figure of the host's single-core speed beside the
    graph tests' results (a timing-bound test's failure means little on a host several times slower).
    """
    def once() -> float:
        start, total = time.perf_counter(), 0
        for i in range(300_000):
            total += i * i
        return time.perf_counter() - start
    return 1e3 * min(once() for _ in range(runs))


def pytest_sessionstart(session):
    if not worker:   # the run's own process (an xdist worker reports through it)
        session.config.stash[_SPEED] = host_speed()


def pytest_terminal_summary(terminalreporter):
    """The graph tests' wall time and CPU figures (pytest_runtest_call above), one line each, after the session, and
    the host's speed; the same lines, with each failure's reason, are appended to the file ``$HEXA_TEST_SUMMARY``
    names (the Makefile prints it after both passes, where a CI log's tail shows it). Only in the run's own process:
    an xdist worker reports through it.
    """
    if worker:
        return
    rows = [(r.nodeid, dict(r.user_properties), r.outcome, r.duration) for stats in terminalreporter.stats.values()
            for r in stats if getattr(r, "when", None) == "call" and "cpu_steal" in dict(r.user_properties)]
    lines = [f"{wall:5.0f} s {props['cpu_used']:6.0f} core-s {100 * props['cpu_steal']:4.0f} % stolen  {outcome:7s} "
             f"{nodeid}" for nodeid, props, outcome, wall in rows]
    if lines:
        terminalreporter.section("Wall time, CPU used and CPU stolen by the hypervisor, of the graph tests' calls")
        for line in lines:
            terminalreporter.write_line(line)
    speed = f"host speed: a pure-Python reference loop took {terminalreporter.config.stash[_SPEED]:.1f} ms " \
            f"(docs/testing.md: 16-18 ms on an idle 2-core AMD EPYC VM, 29-37 ms there beside a running graph)"
    terminalreporter.write_line(speed)
    path = os.environ.get("HEXA_TEST_SUMMARY")
    if path:
        failed = [f"{r.outcome.upper()} {r.nodeid} ({r.when}): {_reason(r)}" for key in ("failed", "error")
                  for r in terminalreporter.stats.get(key, [])]
        marks = terminalreporter.config.getoption("markexpr") or "all"
        with open(path, "a") as f:
            f.write("\n".join([f"== pytest -m {marks!r}: {speed}", *lines, *failed]) + "\n")


def _reason(report) -> str:
    """A failed report's one-line reason (its exception's message, first line, at most 300 characters)."""
    crash = getattr(report.longrepr, "reprcrash", None)
    text = crash.message if crash is not None else str(report.longrepr)
    return text.splitlines()[0][:300] if text else "?"
