"""``hexa report BAG``: the contact figures of a recorded run (hexa_control.experiments.bag_report), from the bag
alone, so the same report comes from a simulated or a real-robot bag.
"""
from __future__ import annotations

import argparse
from pathlib import Path


def _run(args: argparse.Namespace) -> int:
    from ..experiments.bag_report import read_bag, write_bag_report

    run = read_bag(args.bag)
    for f in write_bag_report(run, args.out):
        print(f"report: {f.resolve()}")
    print(f"{len(run.series)} series, {len(run.iterations)} learning iterations")
    return 0


def register(sub) -> None:
    parser = sub.add_parser("report", help="contact figures from a recorded bag", description=__doc__)
    parser.add_argument("bag", type=Path, help="rosbag2 directory")
    parser.add_argument("--out", type=Path, default=Path("report"), help="folder for the figures")
    parser.set_defaults(func=_run)
