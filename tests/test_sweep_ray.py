"""The touch sweep on Ray (hexa sweep touch): on a local instance, its records equal a serial loop over run_cell
(run_touch) bit for bit and a cell that raises does not stop it; killed mid-run and run again, it resumes with the
same records; on a real two-node cluster (``ray start`` on loopback, separate processes) that loses its second
node mid-sweep, every cell is there once and the records are unchanged.
"""
from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
import pytest

from hexa_control.experiments import sweep as sweep_module
from hexa_control.experiments.sweep import TIMING, Cell, SweepFiles, run_cell, run_sweep, sweep_cells

pytestmark = pytest.mark.slow

GRID = {"stiffness": [5000.0, 50000.0], "depth": [0.001, 0.003]}   # 4 cells of one iteration: ~4 s each here
RAY = Path(sys.executable).with_name("ray")


def serial(cells: list[Cell]) -> pd.DataFrame:
    """The records of ``cells`` by a loop over run_cell in this process (no Ray), less the timing columns."""
    return deterministic(pd.DataFrame([row for c in cells for row in run_cell(c)]))


def deterministic(records: pd.DataFrame) -> pd.DataFrame:
    return records[[c for c in records.columns if c not in TIMING]].reset_index(drop=True)


def assert_same(records: pd.DataFrame, expected: pd.DataFrame) -> None:
    """Every value of ``records`` (less the timing columns) equal to ``expected``'s, exactly (a failed cell's NaN in
    a file makes its integer columns float: the values are compared, not the dtypes).
    """
    pd.testing.assert_frame_equal(deterministic(records), expected, check_dtype=False, check_exact=True)


def sweep_command(out: Path, *extra: str) -> list[str]:
    grid = [a for name, values in GRID.items() for a in ("--grid", f"{name}={','.join(map(str, values))}")]
    return [sys.executable, "-m", "hexa_cli.main", "sweep", "touch", *grid, "--iterations", "1", "--out", str(out),
            *extra]


def wait_for_parts(files: SweepFiles, count: int, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not (files.parts.is_dir() and len(list(files.parts.glob("*.parquet"))) >= count):
        assert proc.poll() is None, f"the sweep ended (status {proc.returncode}) before {count} cell(s) were done"
        assert time.monotonic() < deadline, f"no {count} finished cell(s) in {timeout} s"
        time.sleep(0.1)


def kill_group(proc: subprocess.Popen) -> None:
    """SIGKILL ``proc``'s process group (it was started in a session of its own), and reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait(timeout=30)


def test_a_local_sweep_equals_the_serial_loop_bit_for_bit_and_goes_on_past_a_cell_that_raises(tmp_path):
    cells = sweep_cells(GRID, iterations=1)
    bad = Cell((("iterations", 1), ("stiffness", 3.0)), seed=0, index=len(cells))   # the plant refuses 3 N/m
    files = SweepFiles(tmp_path / "s.parquet")
    done = []
    result = run_sweep(cells + [bad], files, workers=2, progress=lambda n, failed: done.append((n, failed)))
    assert (result["ran"], result["skipped"], result["failed"]) == (5, 0, 1)
    assert [n for n, _ in done] == [1, 2, 3, 4, 5] and done[-1][1] == 1
    records = pd.read_parquet(files.out)
    good = records[records["key"] != bad.key]
    assert_same(good, serial(cells))
    failed = records[records["key"] == bad.key]
    assert len(failed) == 1 and "need stiffness in [10, 1e7] N/m" in failed["error"].iloc[0]
    summary = result["summary"]
    assert summary["failed"].tolist() == [False] * 4 + [True]
    assert summary["key"].tolist() == [c.key for c in cells + [bad]]
    # run again: nothing to do, the same files
    again = run_sweep(cells + [bad], files, workers=2)
    assert (again["ran"], again["skipped"]) == (0, 5)
    assert pd.read_parquet(files.out).equals(records)


def test_a_cell_whose_worker_dies_past_its_retries_is_lost_not_recorded_and_run_by_the_next_run(tmp_path,
                                                                                                monkeypatch):
    cells = sweep_cells({"stiffness": [5000.0, 50000.0], "depth": [0.003]}, iterations=1)
    deadly = cells[1].key

    def dies_on_one(cell):   # a closure: Ray ships it by value, so its workers run it
        if cell.key == deadly:
            os._exit(1)      # the worker process dies, as on an out-of-memory kill
        return sweep_module._ray_cell(cell)

    files = SweepFiles(tmp_path / "s.parquet")
    with monkeypatch.context() as patch:
        patch.setattr(sweep_module, "_ray_cell", dies_on_one)
        first = run_sweep(cells, files, workers=2)
    assert list(first["lost"]) == [deadly] and first["failed"] == 0
    assert files.done() == {cells[0].key}            # the lost cell is not recorded as done, nor as failed
    again = run_sweep(cells, files, workers=2)
    assert (again["ran"], again["skipped"], again["lost"]) == (1, 1, {})
    assert_same(pd.read_parquet(files.out), serial(cells))


def test_a_sweep_killed_mid_run_resumes_where_it_stopped_with_the_same_records(tmp_path):
    out = tmp_path / "s.parquet"
    files = SweepFiles(out)
    proc = subprocess.Popen(sweep_command(out, "--workers", "1"), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_parts(files, 1, proc)
    finally:
        kill_group(proc)   # the sweep and its local Ray instance
    kept = files.done()
    cells = sweep_cells(GRID, iterations=1)
    assert 1 <= len(kept) < len(cells) and not out.exists()
    run = subprocess.run(sweep_command(out, "--workers", "1"), capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert f"{len(cells) - len(kept)} run, {len(kept)} already in" in run.stdout
    records = pd.read_parquet(out)
    assert records.groupby("key").size().tolist() == [1] * len(cells)   # one iteration each: every cell once
    assert_same(records, serial(cells))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ray_node(*args: str, log: Path) -> subprocess.Popen:
    """``ray start --block ...`` in a session of its own (its raylet and workers die with its group)."""
    return subprocess.Popen([str(RAY), "start", "--block", "--num-cpus", "1", "--disable-usage-stats", *args],
                            start_new_session=True, stdout=log.open("w"), stderr=subprocess.STDOUT)


def nodes_alive(address: str) -> int:
    code = ("import ray; ray.init(address=%r, log_to_driver=False, configure_logging=False); "
            "print(sum(n['Alive'] for n in ray.nodes()))" % address)
    return int(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                              check=True).stdout.strip().splitlines()[-1])


def test_a_cluster_that_loses_its_second_node_mid_sweep_keeps_every_cell_once_and_unchanged(tmp_path):
    port = free_port()
    address = f"127.0.0.1:{port}"
    # a short temp dir of its own: Ray's sockets live in it, and a Unix socket's path has at most 107 bytes
    temp = Path(tempfile.mkdtemp(prefix="ray", dir="/tmp"))
    head = ray_node("--head", "--port", str(port), "--node-ip-address", "127.0.0.1", "--include-dashboard",
                    "false", "--temp-dir", str(temp), log=tmp_path / "head.log")
    second = None
    try:
        deadline = time.monotonic() + 60
        while True:   # the head answers
            try:
                if nodes_alive(address) == 1:
                    break
            except subprocess.CalledProcessError:
                pass
            assert time.monotonic() < deadline, (tmp_path / "head.log").read_text()[-2000:]
            time.sleep(1.0)
        second = ray_node("--address", address, "--node-ip-address", "127.0.0.1", log=tmp_path / "second.log")
        deadline = time.monotonic() + 60
        while nodes_alive(address) < 2:
            assert time.monotonic() < deadline, (tmp_path / "second.log").read_text()[-2000:]
            time.sleep(1.0)
        out = tmp_path / "s.parquet"
        files = SweepFiles(out)
        sweep = subprocess.Popen(sweep_command(out, "--address", address, "--workers", "2"),
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wait_for_parts(files, 1, sweep)
        # mid-sweep: its raylet and the worker running a cell. Each node has one CPU and the sweep keeps two cells in
        # flight, so the second node holds one from the start: the cell it began with if the head's was the first
        # written, else the next, which the driver sends it as soon as its first returns (a cell takes about 4 s)
        kill_group(second)
        killed_at = len(files.done())
        stdout, stderr = sweep.communicate(timeout=300)
        assert sweep.returncode == 0, stderr[-3000:]
        deadline = time.monotonic() + 60
        while nodes_alive(address) != 1:   # the cluster saw its second node die
            assert time.monotonic() < deadline, "the head still counts the killed node alive after 60 s"
            time.sleep(1.0)
    finally:
        for node in (second, head):
            if node is not None and node.poll() is None:
                kill_group(node)
        shutil.rmtree(temp, ignore_errors=True)
    cells = sweep_cells(GRID, iterations=1)
    assert killed_at < len(cells), "the second node was killed after the sweep had finished"
    records = pd.read_parquet(out)
    assert records.groupby("key").size().tolist() == [1] * len(cells)
    assert_same(records, serial(cells))
    assert (records["error"] == "").all()
