"""Load for a slow hour on purpose: ``python tools/duty.py DUTY [PROCESSES]`` keeps PROCESSES (default 2) processes
each busy ``DUTY`` of every 10 ms (0 < DUTY < 1) until killed. With 0.3 on both cores beside
``pytest -m graph`` it shows which graph tests judge the host's speed (docs/testing.md, Known marginal tests).
"""
from __future__ import annotations

import os
import sys
import time

PERIOD = 0.01   # [s]


def main(argv: list[str]) -> int:
    duty = float(argv[0])
    processes = int(argv[1]) if len(argv) > 1 else 2
    if not 0.0 < duty < 1.0 or processes < 1:
        raise SystemExit(f"need 0 < DUTY < 1 and PROCESSES >= 1, got {argv}")
    for _ in range(processes - 1):
        if os.fork() == 0:
            break
    while True:
        start = time.perf_counter()
        while time.perf_counter() - start < duty * PERIOD:
            pass
        time.sleep((1.0 - duty) * PERIOD)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
