"""``hexa sweep touch``: the touch task over a grid or a seeded random sample of obstacles, robots and tasks, on
Ray (hexa_control.experiments.sweep): local by default, a cluster with ``--address``. Run again with the same
command, a sweep that was stopped goes on where it stopped.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _run_touch(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from ..experiments.sweep import SweepFiles, parse_grid, parse_range, run_sweep, sweep_cells

    try:
        grid = dict(parse_grid(g) for g in args.grid)
        ranges = dict(parse_range(r) for r in args.random)
        if len(grid) != len(args.grid) or len(ranges) != len(args.random):
            raise ValueError("an axis is given twice")
        if args.workers is not None and args.workers < 1:
            raise ValueError(f"--workers must be >= 1, got {args.workers}")
        cells = sweep_cells(grid, ranges, args.samples, args.seed, args.repeats, args.iterations)
        # each cell's task is built before any runs (the tool's rest, which a depth is measured from, once per robot
        # variant): a value the task refuses stops the sweep here, not in a worker
        from ..experiments.touch_task import touch_task

        for c in cells:
            touch_task(**dict(c.options), seed=c.seed)
    except ValueError as err:
        print(f"hexa sweep touch: {err}", file=sys.stderr)
        return 2
    files = SweepFiles(args.out)
    held = files.read()
    held = held[held["key"].isin({c.key for c in cells})].drop_duplicates("key") if held is not None else None
    failed_before = int((held["error"] != "").sum()) if held is not None else 0
    bar = tqdm(total=len(cells), initial=0 if held is None else len(held), desc="cells", unit="cell")
    bar.set_postfix(failed=failed_before)

    def progress(done: int, failed: int) -> None:
        bar.update(done - bar.n)
        bar.set_postfix(failed=failed_before + failed)

    try:
        with bar:
            result = run_sweep(cells, files, args.workers, args.address, progress)
    except ValueError as err:
        print(f"hexa sweep touch: {err}", file=sys.stderr)
        return 2
    summary = result["summary"]
    print(f"{len(cells)} cells: {result['ran']} run, {result['skipped']} already in {args.out}, "
          f"{int(summary['failed'].sum())} failed, {int(summary['converged'].sum())} converged; "
          f"{result['seconds']:.1f} s")
    print(f"records: {args.out.resolve()}\nsummary: {files.summary.resolve()}")
    if result["lost"]:
        print(f"hexa sweep touch: {len(result['lost'])} cell(s) could not be run (Ray lost their worker or node past "
              f"its retries; the first: {next(iter(result['lost'].values()))}); run the same command again to run "
              "them", file=sys.stderr)
        return 1
    return 0


def register(sub) -> None:
    parser = sub.add_parser("sweep", help="the touch task over a grid of obstacles, robots and tasks (on Ray)",
                            description=__doc__)
    kinds = parser.add_subparsers(dest="kind", required=True, metavar="kind")
    touch = kinds.add_parser("touch", help="a grid or a random sample of touch tasks (hexa experiment touch's)",
                             description=__doc__)
    touch.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...",
                       help="an axis and its values: an option of hexa experiment touch (stiffness, depth, damping, "
                            "slope, direction, force-desired, law, initial, approach, force-path, ...) or of the "
                            "robot (motor-spread, friction-torque, backlash, ft-noise-scale); repeatable")
    touch.add_argument("--random", action="append", default=[], metavar="NAME=LO:HI",
                       help="an axis drawn uniformly from [LO, HI], --samples points (each with every grid point)")
    touch.add_argument("--samples", type=int, default=0, help="with --random: how many points")
    touch.add_argument("--seed", type=int, default=0,
                       help="the random sample's seed, and the robots': repeat r runs on seed + r (default 0)")
    touch.add_argument("--repeats", type=int, default=1, help="each cell this many times, on seeds seed, seed + 1, ...")
    touch.add_argument("--iterations", type=int, default=15, help="learning trials per cell (default 15)")
    touch.add_argument("--out", type=Path, required=True,
                       help="the records (Parquet); the summary goes beside it (.summary.parquet)")
    touch.add_argument("--workers", type=int, help="at most this many cells at once (default: every CPU Ray has)")
    touch.add_argument("--address", help="join this Ray cluster (ray start --head's address; default: a local "
                                         "instance on this machine's cores)")
    touch.set_defaults(func=_run_touch)
