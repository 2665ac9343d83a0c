"""Bounds on the figures of deterministic runs (issue 30): the in-process experiments give the same numbers from the
same code (the lockstep loop, seeded noise), so their tests bound each figure at its measured value with a stated
tolerance, not at the paper's goal, which may sit several times away. A figure that moves beyond its tolerance is
a regression, or an intended change: then re-measure, and say so in the test's comment and the closing note.
"""
from __future__ import annotations

import numpy as np

__all__ = ["REL", "assert_measured"]

REL = 0.10   # the default tolerance: 10 % of the measured figure (the runs are bit-identical here; the margin is for
             # a platform's floating point and PyBullet build, and is far below the 1.4-5x a regression moved them)


def assert_measured(name: str, value, measured, rel: float = REL, abs_tol: float = 0.0) -> None:
    """``value`` (a number or an array) within ``rel`` of ``measured`` (or ``abs_tol``, whichever is larger), each
    element; the message names the figure, both numbers and the tolerance.
    """
    value, measured = np.asarray(value, dtype=float), np.asarray(measured, dtype=float)
    tolerance = np.maximum(rel * np.abs(measured), abs_tol)
    off = ~(np.abs(value - measured) <= tolerance)   # a NaN figure (no touch, an empty window) is off too
    assert not np.any(off) and value.shape == measured.shape, (
        f"{name}: {np.round(value, 6).tolist()} against the measured {np.round(measured, 6).tolist()} "
        f"(tolerance {np.round(tolerance, 6).tolist()}): a regression, or an intended change to re-measure")
