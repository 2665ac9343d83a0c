"""Shared fixtures. rclpy needs a log directory even where HOME is unset (CI)."""
from __future__ import annotations

import hashlib
import os
import random
import tempfile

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
