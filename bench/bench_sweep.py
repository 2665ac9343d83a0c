"""The touch sweep's benchmark (``make bench``; issue 32): a grid over stiffness (4) x depth (3) x motor spread (2),
15 iterations a cell, run once as a serial loop in this process (run_cell per cell: run_touch, no Ray) and once
through ``hexa sweep touch`` on a local Ray with ``--workers`` (2 by default), side by side in one run.

Prints each run's wall time, the speed-up, the peak resident memory of the serial process and of the sweep's
workers (each cell's worker's, from the records), and whether the sweep's records equal the serial loop's, bit for
bit (every column but the timing ones). ``--quick`` runs a 4-cell grid of 2 iterations (a smoke run).
"""
from __future__ import annotations

import argparse
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from hexa_control.experiments.sweep import TIMING, SweepFiles, run_cell, sweep_cells

GRID = {"stiffness": [1000.0, 5000.0, 50000.0, 200000.0], "depth": [0.001, 0.003, 0.006], "motor_spread": [0.0, 0.1]}
QUICK = {"stiffness": [5000.0, 50000.0], "depth": [0.003], "motor_spread": [0.0, 0.1]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    grid, iterations = (QUICK, 2) if args.quick else (GRID, 15)
    cells = sweep_cells(grid, iterations=iterations)
    print(f"# touch sweep: {len(cells)} cells of {iterations} iterations; {platform.node()}, "
          f"{platform.processor() or platform.machine()}, {time.strftime('%Y-%m-%d')}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        serial = pd.DataFrame([row for c in cells for row in run_cell(c)])
        serial_s = time.perf_counter() - t0
        import resource

        serial_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        print(f"serial loop (run_touch per cell, one process): {serial_s:.1f} s, peak RSS {serial_mb:.0f} MB",
              flush=True)
        out = Path(tmp) / "sweep.parquet"
        command = [sys.executable, "-m", "hexa_cli.main", "sweep", "touch", "--iterations", str(iterations),
                   "--workers", str(args.workers), "--out", str(out)]
        command += [a for name, values in grid.items()
                    for a in ("--grid", f"{name.replace('_', '-')}={','.join(map(repr, values))}")]
        t0 = time.perf_counter()
        subprocess.run(command, check=True, stderr=subprocess.DEVNULL)
        swept_s = time.perf_counter() - t0
        records = pd.read_parquet(out)
        summary = pd.read_parquet(SweepFiles(out).summary)
    columns = [c for c in serial.columns if c not in TIMING]
    same = records[columns].reset_index(drop=True).equals(serial[columns].reset_index(drop=True))
    print(f"hexa sweep touch --workers {args.workers} (local Ray): {swept_s:.1f} s (Ray's start included), "
          f"{serial_s / swept_s:.2f}x the serial loop (goal >= 1.8x with 2 workers); workers' peak RSS "
          f"{records['peak_rss_mb'].max():.0f} MB each")
    print(f"records equal to the serial loop's, bit for bit: {'yes' if same else 'NO'}; "
          f"{int(summary['converged'].sum())} of {len(summary)} cells converged, {int(summary['failed'].sum())} "
          "failed")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
