"""Bounds on the figures of deterministic runs (issue 30): the in-process experiments give the same numbers from the
same code (the lockstep loop, seeded noise), so their tests bound each figure at its measured value with a stated
tolerance, not at the paper's goal, which may sit several times away. A figure that moves beyond its tolerance is
a regression, or an intended change: then re-measure, and say so in the test's comment and the closing note.
"""
from __future__ import annotations

import os

import llvmlite.binding
import numpy as np

__all__ = ["REL", "HOST_CPU", "assert_measured", "on_host"]

# what numba compiles the plant's closure kernel and the identification's fit for (the host's CPU, as LLVM names
# it). The long closed-loop runs amplify its last bits: on the 2-core VM kind of 2026-12-25 (znver3) Table 4's
# paper-law final came out 1.191 N, on the kind its figures were first measured on (2026-12-24) 0.369 N, the same
# code; here NUMBA_CPU_NAME=generic moves them again (the slope obstacle's 4th final 1.35 -> 1.76 N), haswell and
# x86-64-v3 do not. So a figure that depends on it is kept per CPU (:func:`on_host`).
HOST_CPU = llvmlite.binding.get_host_cpu_name()
# HEXA_MEASURE=1: assert_measured prints each figure (MEASURED name: value) instead of judging it, to re-measure
MEASURE = os.environ.get("HEXA_MEASURE") == "1"


def on_host(default, **by_cpu):
    """The figures measured on this host's CPU (``by_cpu``: {LLVM CPU name: figures}), else ``default`` (those
    measured first, on the 2026-12-24 kind).
    """
    return by_cpu.get(HOST_CPU, default)

REL = 0.10   # the default tolerance: 10 % of the measured figure (the runs are bit-identical here; the margin is for
             # a platform's floating point and PyBullet build, and is far below the 1.4-5x a regression moved them)


def assert_measured(name: str, value, measured, rel: float = REL, abs_tol: float = 0.0) -> None:
    """``value`` (a number or an array) within ``rel`` of ``measured`` (or ``abs_tol``, whichever is larger), each
    element; the message names the figure, both numbers and the tolerance.
    """
    value, measured = np.asarray(value, dtype=float), np.asarray(measured, dtype=float)
    if MEASURE:
        print(f"MEASURED {name}: {np.round(value, 6).tolist()} (the test's: {np.round(measured, 6).tolist()})")
        return
    tolerance = np.maximum(rel * np.abs(measured), abs_tol)
    off = ~(np.abs(value - measured) <= tolerance)   # a NaN figure (no touch, an empty window) is off too
    assert not np.any(off) and value.shape == measured.shape, (
        f"{name}: {np.round(value, 6).tolist()} against the measured {np.round(measured, 6).tolist()} "
        f"(tolerance {np.round(tolerance, 6).tolist()}): a regression, or an intended change to re-measure")
