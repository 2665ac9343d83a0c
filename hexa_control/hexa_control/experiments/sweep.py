"""Sweeps of the touch task (``hexa sweep touch``): a grid, or a seeded random sample, of touch tasks over the
obstacle, the robot and the task, each cell one :func:`~.touch_task.run_touch` (in process; the lockstep graph
equals it, as tested), run on Ray (local by default, or a cluster) and kept in Parquet.

A cell is its task's options (:data:`~.touch_task.TASK_OPTIONS`' names, the iterations among them) and its seed
(the robot variant's: the motor spread and the F/T noise). It is keyed by both: a sweep that is stopped, or that
loses a worker, is run again with the same command and runs only the cells its file does not hold.

Seeds: repeat r of every cell runs on seed ``seed + r``. So the cells of one repeat share their robot (common
random numbers): across stiffness and depth a map compares one robot on different surfaces, not different robots.

Files: ``OUT`` (Parquet) holds one row per cell and iteration (the touch task's records, the cell's options and
seed, or one row with the error of a cell that raised); ``OUT`` with the suffix ``.summary.parquet`` holds one
row per cell (:func:`summarise`). While the sweep runs, each finished cell is a file of its own in ``OUT.parts/``
(written whole, then renamed: a killed sweep leaves no half cell); the two files are written from them at the end.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import os
import resource
import time
import traceback
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .touch_task import TASK_OPTIONS, TouchGoals, TouchRecord, run_touch, touch_task

__all__ = ["AXES", "Cell", "parse_grid", "parse_range", "sweep_cells", "run_cell", "summarise", "SweepFiles",
           "run_sweep"]

# what a sweep may vary: the touch task's options but the seed (the repeats set it), named as on the command line
AXES = {name.replace("_", "-"): name for name in TASK_OPTIONS if name != "seed"}
# the records' columns: the touch task's, its B_d and K_d renamed (damping and stiffness name the obstacle's)
RENAMED = {"damping": "b_d", "stiffness": "k_d"}
RECORD_FIELDS = tuple(RENAMED.get(f, f) for f in TouchRecord.__dataclass_fields__)
# columns that differ from run to run of the same cell (the others are the same, bit for bit)
TIMING = ("wall_time", "peak_rss_mb", "host", "node")


def _option(axis: str) -> str:
    if axis not in AXES:
        raise ValueError(f"unknown sweep axis {axis!r}; allowed: {', '.join(sorted(AXES))}")
    return AXES[axis]


def _value(option: str, text):
    """``text`` (or a value) in the type of the touch task's option (a float where its default is None or a
    number): 5000 and 5000.0 are one value, and one key.
    """
    default = TASK_OPTIONS[option]
    try:
        if isinstance(default, str):
            return str(text)
        if isinstance(default, int) and not isinstance(default, bool):
            return int(text)
        return float(text)
    except ValueError:
        raise ValueError(f"sweep axis {option.replace('_', '-')}: {text!r} is not a "
                         f"{'whole number' if isinstance(default, int) else 'number'}") from None


def parse_grid(text: str) -> tuple[str, list]:
    """``NAME=V1,V2,...`` -> (option, values). ValueError naming what is wrong."""
    axis, sep, values = text.partition("=")
    option = _option(axis.strip())
    items = [v.strip() for v in values.split(",") if v.strip()]
    if not sep or not items:
        raise ValueError(f"--grid wants NAME=V1,V2,..., got {text!r}")
    parsed = [_value(option, v) for v in items]
    if len(set(parsed)) != len(parsed):
        raise ValueError(f"--grid {axis}: a value given twice in {text!r}")
    return option, parsed


def parse_range(text: str) -> tuple[str, tuple[float, float]]:
    """``NAME=LO:HI`` -> (option, (lo, hi)) of a numeric option. ValueError naming what is wrong."""
    axis, sep, bounds = text.partition("=")
    option = _option(axis.strip())
    if isinstance(TASK_OPTIONS[option], str):
        raise ValueError(f"--random {axis}: a range needs a numeric axis; {axis} takes names (use --grid)")
    lo, colon, hi = bounds.partition(":")
    if not sep or not colon:
        raise ValueError(f"--random wants NAME=LO:HI, got {text!r}")
    lo, hi = float(_value(option, lo)), float(_value(option, hi))
    if not lo < hi:
        raise ValueError(f"--random {axis}: need LO < HI, got {lo} and {hi}")
    return option, (lo, hi)


@dataclass(frozen=True)
class Cell:
    """One touch task of a sweep: ``options`` (sorted (name, value) pairs of TASK_OPTIONS' names, the others at
    their defaults), ``seed`` (the robot variant's) and ``repeat`` (which repeat of its options it is); ``index``
    its place in the sweep (the files' order).
    """

    options: tuple[tuple[str, object], ...]
    seed: int
    repeat: int = 0
    index: int = 0

    @property
    def key(self) -> str:
        """The cell's identity: a hash of every task option (the defaults included) and its seed, not of its place
        in the sweep.
        """
        return hashlib.sha256(json.dumps(self.values(), sort_keys=True).encode()).hexdigest()[:20]

    def values(self) -> dict:
        """Every task option of the cell, the defaults included (NaN for an unset height or depth), and its seed."""
        values = TASK_OPTIONS | dict(self.options) | {"seed": self.seed}
        return {k: np.nan if v is None else v for k, v in values.items()}

    def head(self) -> dict:
        """The columns that name the cell in its rows."""
        return {"cell": self.index, "key": self.key, "repeat": self.repeat} | self.values()

    def failed(self, error: str) -> list[dict]:
        """The one row of the cell failed with ``error`` (iteration -1, no goal met)."""
        return [self.head() | {f: np.nan for f in RECORD_FIELDS} | {"iteration": -1}
                | {f"met_{g}": False for g in TouchGoals.NAMES} | {"surface_height": np.nan, "error": error}
                | {"wall_time": np.nan, "peak_rss_mb": np.nan, "host": "", "node": ""}]


def sweep_cells(grid: dict[str, list] | None = None, ranges: dict[str, tuple[float, float]] | None = None,
                samples: int = 0, seed: int = 0, repeats: int = 1, iterations: int = 15) -> list[Cell]:
    """The cells of a sweep: the product of the ``grid`` ({option: values}), times ``samples`` points drawn
    uniformly from ``ranges`` ({option: (lo, hi)}, numpy's default_rng(seed)), times ``repeats`` (repeat r on seed
    ``seed + r``), each ``iterations`` long (no axis at all: one cell of the defaults). ValueError for an axis
    both a grid and a range, the iterations, the seed or an unknown name as an axis, both height and depth, a range
    without samples, or two cells of one key.
    """
    grid, ranges = dict(grid or {}), dict(ranges or {})
    if set(grid) & set(ranges):
        raise ValueError(f"an axis is both a grid and a range: {sorted(set(grid) & set(ranges))}")
    if "iterations" in grid or "iterations" in ranges:
        raise ValueError("the iterations are --iterations, not an axis")
    unknown = sorted((set(grid) | set(ranges)) - set(AXES.values()))
    if unknown:
        raise ValueError(f"unknown sweep axes {unknown}; allowed: {sorted(AXES.values())}")
    if {"height", "depth"} <= set(grid) | set(ranges):
        raise ValueError("sweep the obstacle's height or its depth, not both")
    if ranges and samples < 1:
        raise ValueError(f"--random needs --samples >= 1, got {samples}")
    if repeats < 1 or iterations < 1:
        raise ValueError(f"need --repeats >= 1 and --iterations >= 1, got {repeats} and {iterations}")
    rng = np.random.default_rng(seed)
    drawn = [{name: float(rng.uniform(lo, hi)) for name, (lo, hi) in sorted(ranges.items())}
             for _ in range(samples)] if ranges else [{}]
    grid = {name: [_value(name, v) for v in values] for name, values in grid.items()}
    names = list(grid)
    cells = []
    for point in itertools.product(*(grid[n] for n in names)):
        for sample in drawn:
            options = dict(zip(names, point, strict=True)) | sample | {"iterations": iterations}
            for r in range(repeats):
                cells.append(Cell(tuple(sorted(options.items())), seed + r, r, len(cells)))
    keys = [c.key for c in cells]
    if len(set(keys)) != len(keys):
        raise ValueError("two cells of the sweep are the same task and seed")
    return cells


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0   # Linux: kB


def run_cell(cell: Cell) -> list[dict]:
    """The cell's rows: one per iteration (its options, seed, records, B_d and K_d as ``b_d`` and ``k_d``, the four
    goals met and the surface's height [m]), or one with the error of a cell that raised (iteration -1). The timing
    columns (TIMING) are the only ones that vary from run to run: the cell's wall time [s], the peak resident memory
    of the process that ran it [MB], its host and (on Ray) its Ray node.
    """
    start = time.perf_counter()
    try:
        task = touch_task(**dict(cell.options), seed=cell.seed)
        result = run_touch(task)
        goals = TouchGoals()
        rows = [cell.head() | {RENAMED.get(k, k): v for k, v in asdict(r).items()}
                | {f"met_{g}": ok for g, ok in goals.met(r, task.force_desired).items()}
                | {"surface_height": task.environment.height, "error": ""} for r in result.records]
    except Exception as exc:   # a cell that raises is recorded as failed, and the sweep goes on
        rows = cell.failed("".join(traceback.format_exception_only(exc)).strip())
    timing = {"wall_time": time.perf_counter() - start, "peak_rss_mb": _peak_rss_mb(), "host": os.uname().nodename,
              "node": ""}
    return [row | timing for row in rows]


def _ray_cell(cell: Cell) -> list[dict]:
    """:func:`run_cell` in a Ray worker, its rows naming the Ray node that ran it."""
    import ray

    node = ray.get_runtime_context().get_node_id()
    return [row | {"node": node} for row in run_cell(cell)]


def summarise(records):
    """One row per cell of the records (a pandas DataFrame of :func:`run_cell`'s rows): its options and seed;
    ``failed`` (and its error); for each goal the first iteration from which it held to the last (NaN: not met
    at the last), ``converged`` (all four held at the last) and ``converged_at`` (the first iteration from which
    all four held); the last iteration's final force, peak, contact share and losses; the cell's wall time.
    """
    import pandas as pd

    rows = []
    for _, group in records.sort_values(["cell", "iteration"]).groupby("cell", sort=True):
        first = group.iloc[0]
        row = {c: first[c] for c in ("cell", "key", "repeat", "seed", *TASK_OPTIONS, "error", "wall_time",
                                     "peak_rss_mb", "host", "node")}
        row["failed"] = bool(first["error"])
        held = {g: group[f"met_{g}"].to_numpy(bool) for g in TouchGoals.NAMES}
        held["all"] = np.logical_and.reduce([held[g] for g in TouchGoals.NAMES])
        its = group["iteration"].to_numpy()
        for name, ok in held.items():
            # the first iteration of the trailing run of True (NaN if the last is not met)
            since = np.nan
            if ok.size and ok[-1] and not row["failed"]:
                start = len(ok) - int(np.argmin(ok[::-1])) if not ok.all() else 0
                since = float(its[start])
            row["converged_at" if name == "all" else f"{name}_met_at"] = since
        row["converged"] = not np.isnan(row["converged_at"])
        last = group.iloc[-1]
        for f in ("final_force", "peak_force", "contact_share_final", "contact_losses"):
            row[f] = last[f] if not row["failed"] else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class SweepFiles:
    """Where a sweep's results live: ``out`` (the records), its summary and the finished cells' parts."""

    out: Path

    @property
    def summary(self) -> Path:
        return self.out.with_suffix(".summary.parquet")

    @property
    def parts(self) -> Path:
        return self.out.with_name(self.out.name + ".parts")

    def read(self):
        """The records held: the out file's and the parts' (one cell once: a part wins), or None."""
        import pandas as pd

        frames = [pd.read_parquet(p) for p in sorted(self.parts.glob("*.parquet"))] if self.parts.is_dir() else []
        if self.out.exists():
            frames.append(pd.read_parquet(self.out))
        if not frames:
            return None
        return pd.concat(frames, ignore_index=True).drop_duplicates(["key", "iteration"], keep="first")

    def done(self) -> set[str]:
        records = self.read()
        return set() if records is None else set(records["key"])

    def add(self, rows: list[dict]) -> None:
        """A finished cell's rows, as a part (written whole, then renamed into place)."""
        import pandas as pd

        self.parts.mkdir(parents=True, exist_ok=True)
        target = self.parts / f"{rows[0]['key']}.parquet"
        tmp = target.with_suffix(".tmp")
        pd.DataFrame(rows).to_parquet(tmp, index=False)
        os.replace(tmp, target)

    def finish(self, cells: list[Cell]):
        """Write the records of ``cells`` (in the sweep's order, each with its place in it) and their summary;
        the parts go. Returns the summary.
        """
        import pandas as pd

        records = self.read()
        if records is None:   # no cell was run (each one lost)
            return pd.DataFrame(columns=["cell", "key", "failed", "converged"])
        order, repeat = {c.key: c.index for c in cells}, {c.key: c.repeat for c in cells}
        records = records[records["key"].isin(order)].assign(cell=lambda d: d["key"].map(order),
                                                             repeat=lambda d: d["key"].map(repeat))
        records = records.sort_values(["cell", "iteration"]).reset_index(drop=True)
        summary = summarise(records)
        for frame, path in ((records, self.out), (summary, self.summary)):
            tmp = path.with_name(path.name + ".tmp")
            frame.to_parquet(tmp, index=False)
            os.replace(tmp, path)
        if self.parts.is_dir():
            for p in self.parts.iterdir():
                p.unlink()
            self.parts.rmdir()
        return summary


def run_sweep(cells: list[Cell], files: SweepFiles, workers: int | None = None, address: str | None = None,
              progress=None) -> dict:
    """Run the ``cells`` that ``files`` does not hold on Ray (``address``: a cluster's; None: a local instance on
    this machine's cores), at most ``workers`` at once (None: as many as Ray has CPUs), each cell a task of one
    CPU; ``progress(done, failed)`` after each. A cell that raises is a failed cell (kept: run again, the sweep
    does not redo it). A task whose worker or node dies is retried by Ray (up to 3 times, on any node); one that
    still cannot be run is ``lost``: {key: Ray's error}, not written, so that the sweep run again runs it. Returns
    {'ran', 'skipped', 'failed', 'lost', 'seconds', 'summary'}. ValueError, before any runs, when ``files`` holds
    cells that are not among ``cells``.
    """
    done = files.done()
    foreign = done - {c.key for c in cells}
    if foreign:   # rewritten with this sweep's cells, the file would lose them
        raise ValueError(f"{files.out} holds {len(foreign)} cell(s) that are not in this sweep (another sweep's "
                         "file?): give another --out, or the sweep that wrote it")
    import ray

    todo = [c for c in cells if c.key not in done]
    start = time.perf_counter()
    failed, finished, lost = 0, len(cells) - len(todo), {}
    if todo:
        # "local": a new instance even where `ray start` left a cluster this machine's ray.init() would join
        ray.init(address=address or "local", include_dashboard=False, log_to_driver=False, configure_logging=False,
                 **({} if address else {"num_cpus": workers or os.cpu_count()}))
        try:
            task = ray.remote(num_cpus=1, max_retries=3)(_ray_cell)
            limit = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
            pending, queue = {}, list(todo)
            while queue or pending:
                while queue and len(pending) < limit:
                    cell = queue.pop(0)
                    pending[task.remote(cell)] = cell
                ready, _ = ray.wait(list(pending), num_returns=1)
                cell = pending.pop(ready[0])
                finished += 1
                try:
                    rows = ray.get(ready[0])
                except Exception as exc:   # run_cell raises nothing: Ray could not run it (worker or node lost)
                    lost[cell.key] = f"{type(exc).__name__}: {exc}".strip()
                else:
                    failed += bool(rows[0]["error"])
                    files.add(rows)
                if progress is not None:
                    progress(finished, failed + len(lost))
        finally:
            ray.shutdown()
    summary = files.finish(cells)
    return {"ran": len(todo), "skipped": len(cells) - len(todo), "failed": failed, "lost": lost,
            "seconds": time.perf_counter() - start, "summary": summary}
