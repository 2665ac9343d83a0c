"""The three workspace conditions of Section II.A.1: each boundary is where an independent formula says.

For each condition we relax the other limits (so only that one can fail), walk from home along a ray,
bisect the first failing point t*, then check that just inside passes, just outside fails with that
condition, and that at t* the independently computed quantity equals its limit.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hexa_kinematics import HexaKinematics
from reference import arm_tips, plate_points, segment_distance
from reference import inverse as reference_inverse

EPS = 1e-7


def only(geometry, condition):
    """A copy of ``geometry`` in which only ``condition``'s limit is active.

    Our rods stay more than 2 d_min apart wherever the arms reach (see test_rods_stay_apart), so for the
    collision boundary the safe distance is raised to 45 mm (home: 46.6 mm) to put a boundary within reach.
    """
    lim, rods = geometry.limits, geometry.rods
    wide = dataclasses.replace(lim, arm_angle=(-math.pi, math.pi), spherical_cone=math.pi,
                               universal_angle=(1e-9, math.pi - 1e-9))
    keep = {"arm_angle": dataclasses.replace(wide, arm_angle=lim.arm_angle),
            "spherical_cone": dataclasses.replace(wide, spherical_cone=lim.spherical_cone),
            "universal_angle": dataclasses.replace(wide, universal_angle=lim.universal_angle)}
    limits = keep.get(condition, wide)
    new_rods = dataclasses.replace(rods, radius=1e-6,
                                   min_distance=0.045 if condition == "rod_distance" else 2e-6)
    return dataclasses.replace(geometry, limits=limits, rods=new_rods)


def first_failure(kin, direction, check, t_max=1.0):
    home = np.array(kin.geometry.home_pose)
    fails = lambda t: any(v.check == check for v in kin.check_workspace(home + t * direction).violations)
    ts = np.linspace(0, t_max, 400)
    hits = [t for t in ts if fails(t)]
    if not hits or fails(0.0):
        return None
    lo, hi = ts[np.searchsorted(ts, hits[0]) - 1], hits[0]
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if fails(mid) else (mid, hi)
    return hi


def independent_value(geometry, pose, theta, check, who):
    A = plate_points(geometry, pose)
    if check == "eq11":
        # at the mathematical limit the sphere |B - A_i| = h_i just touches the arm's circle
        i = who[0] - 1
        thetas = np.linspace(-math.pi, math.pi, 200001)
        B = arm_tips(geometry, np.tile(thetas[:, None], (1, 6)))[:, i]
        dist = np.linalg.norm(B - A[i], axis=1)
        h = geometry.rod_lengths[i]
        return min(abs(dist.max() - h), abs(dist.min() - h)), 0.0
    B = arm_tips(geometry, theta)
    i = who[0] - 1
    if check == "arm_angle":
        lo, hi = geometry.limits.arm_angle
        return theta[i], (lo if abs(theta[i] - lo) < abs(theta[i] - hi) else hi)
    if check == "universal_angle":
        arm, rod = B[i] - geometry.base_joints[i], A[i] - B[i]
        ang = math.acos(arm @ rod / np.linalg.norm(arm) / np.linalg.norm(rod))  # eq. (13)
        lo, hi = geometry.limits.universal_angle
        return ang, (lo if abs(ang - lo) < abs(ang - hi) else hi)
    if check == "spherical_cone":
        home = np.array(geometry.home_pose)
        A0 = plate_points(geometry, home)
        B0 = arm_tips(geometry, reference_inverse(geometry, home))
        from reference import rotation
        axis = rotation(pose) @ rotation(home).T @ (B0[i] - A0[i])
        rod = B[i] - A[i]
        return math.acos(axis @ rod / np.linalg.norm(axis) / np.linalg.norm(rod)), geometry.limits.spherical_cone
    if check == "rod_distance":
        j = who[1] - 1
        return segment_distance(A[i], B[i], A[j], B[j]), geometry.rods.min_distance
    raise AssertionError(check)


DIRECTIONS = np.random.default_rng(7).normal(size=(60, 6)) * [0.05, 0.05, 0.05, 0.5, 0.5, 0.5]


@pytest.mark.parametrize("check, condition", [("eq11", "mathematical"), ("arm_angle", "joint_limits"),
                                              ("universal_angle", "joint_limits"),
                                              ("spherical_cone", "joint_limits"),
                                              ("rod_distance", "collision")])
def test_boundary_is_where_the_condition_says(geometry, check, condition):
    g = only(geometry, check)
    kin = HexaKinematics(g)
    home = np.array(g.home_pose)
    for direction in DIRECTIONS:
        t = first_failure(kin, direction, check)
        if t is not None:
            break
    else:
        pytest.fail(f"no direction reaches the {check} boundary")
    inside = kin.check_workspace(home + (t - EPS) * direction)
    outside = kin.check_workspace(home + (t + EPS) * direction)
    assert not any(v.check == check for v in inside.violations)
    hits = [v for v in outside.violations if v.check == check]
    assert hits and all(v.condition == condition for v in hits)
    assert not outside.passed(condition)
    with pytest.raises(Exception, match=check):
        kin.inverse(home + (t + EPS) * direction)
    pose = home + t * direction
    # the arm angles just inside, by the independent solver (tests/reference.py), not the project's IK (eq. 11's
    # own value needs none: it sweeps the arm's circle)
    theta = None if check == "eq11" else reference_inverse(g, home + (t - EPS) * direction)
    value, limit = independent_value(g, pose, theta, check, hits[0].chains)
    tol = {"eq11": 2e-6, "rod_distance": 1e-6}.get(check, 1e-5)
    assert abs(value - limit) <= tol, f"{check}: independent value {value} vs limit {limit} at the boundary"


def test_home_is_well_inside(kin, geometry):
    report = kin.check_workspace(geometry.home_pose)
    assert report.ok
    assert np.all(report.ratio < 0.9)
    assert np.all(report.cone_angle < 0.5 * geometry.limits.spherical_cone)
    assert report.rod_distance.min() > 2 * geometry.rods.min_distance


def test_rods_stay_apart(kin, geometry):
    """With the real limits, the rods keep well clear of d_min over the whole reachable box."""
    lo, hi = geometry.workspace_box
    poses = lo + (hi - lo) * np.random.default_rng(3).random((3000, 6))
    distances = [kin.check_workspace(p).rod_distance.min() for p in poses if kin.check_workspace(p).ok]
    assert min(distances) > 2 * geometry.rods.min_distance


def test_report_rejects_batches(kin, geometry):
    with pytest.raises(ValueError, match="one pose"):
        kin.check_workspace(np.tile(geometry.home_pose, (2, 1)))
    with pytest.raises(ValueError, match="condition must be one of"):
        kin.check_workspace(geometry.home_pose).passed("gravity")
