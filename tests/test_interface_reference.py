"""docs/interfaces.md is what the nodes declare today: generated from them (``make docs``), compared here."""
from __future__ import annotations

import subprocess
import sys

from hexa_cli.reference import DEFAULT_PATH


def test_the_interface_reference_is_up_to_date():
    run = subprocess.run([sys.executable, "-m", "hexa_cli.reference", "--check", str(DEFAULT_PATH)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-4000:]
