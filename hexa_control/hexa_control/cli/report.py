"""``hexa report BAG``: the contact figures of a recorded run (hexa_control.experiments.bag_report), from the bag
alone, so the same report comes from a simulated or a real-robot bag. ``hexa report sweep FILE``: the heat maps of
a touch sweep's records (hexa_control.experiments.sweep_report).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _run(args: argparse.Namespace) -> int:
    if str(args.bag) == "sweep" and args.file is not None:
        return _run_sweep(args.file, args.out)
    if str(args.bag) == "sweep" and not args.bag.exists():
        print("hexa report sweep: needs the sweep's records: hexa report sweep FILE", file=sys.stderr)
        return 2
    if args.file is not None:
        print(f"hexa report: one bag, or 'sweep FILE'; got {args.bag} and {args.file}", file=sys.stderr)
        return 2
    from ..experiments.bag_report import read_bag, write_bag_report

    run = read_bag(args.bag)
    for f in write_bag_report(run, args.out):
        print(f"report: {f.resolve()}")
    print(f"{len(run.series)} series, {len(run.iterations)} learning iterations")
    return 0


def _run_sweep(file: Path, out: Path) -> int:
    from ..experiments.sweep_report import plot_sweep, read_summary, sweep_map

    try:
        summary = read_summary(file)
        path = plot_sweep(out / f"{file.stem}_map.png", summary)
    except (FileNotFoundError, ValueError) as err:
        print(f"hexa report sweep: {err}", file=sys.stderr)
        return 2
    print(sweep_map(summary).to_string(index=False))
    print(f"report: {path.resolve()}")
    return 0


def register(sub) -> None:
    parser = sub.add_parser("report", help="contact figures from a recorded bag", description=__doc__)
    parser.add_argument("bag", type=Path, help="rosbag2 directory, or 'sweep' followed by a sweep's records")
    parser.add_argument("file", type=Path, nargs="?", help="after 'sweep': the records (hexa sweep touch --out)")
    parser.add_argument("--out", type=Path, default=Path("report"), help="folder for the figures")
    parser.set_defaults(func=_run)
