"""Inverse kinematics (eqs. 1-7): closure, branch, batch behaviour and errors."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexa_kinematics import WorkspaceError
from reference import arm_tips, closure_error, plate_points
from reference import inverse as reference_inverse


def box_poses(geometry, n, seed):
    lo, hi = geometry.workspace_box
    return lo + (hi - lo) * np.random.default_rng(seed).random((n, 6))


@st.composite
def workspace_pose(draw, geometry):
    lo, hi = geometry.workspace_box
    return np.array([draw(st.floats(float(a), float(b))) for a, b in zip(lo, hi, strict=True)])


def test_closure_on_thousands_of_poses(kin, geometry):
    poses = box_poses(geometry, 20000, seed=10)
    theta, ok = kin.inverse(poses, valid_mask=True)
    assert ok.mean() > 0.5, "the workspace box should be mostly reachable"
    err = closure_error(geometry, poses[ok], theta[ok])
    assert err.max() <= 1e-12, f"closure |B_i - A_i| - h_i up to {err.max():.3g} m"


def test_closure_property(kin, geometry):
    @given(workspace_pose(geometry))
    def check(pose):
        theta, ok = kin.inverse(pose, valid_mask=True)
        if ok:
            assert closure_error(geometry, pose, theta).max() <= 1e-12
        else:
            assert not kin.check_workspace(pose).ok

    check()


def test_knee_out_branch(kin, geometry):
    """The root of eq. (7) keeps B_i on the outer side of the line C_i A_i (arms outward)."""
    poses = box_poses(geometry, 2000, seed=11)
    theta, ok = kin.inverse(poses, valid_mask=True)
    A = plate_points(geometry, poses[ok])
    B = arm_tips(geometry, theta[ok])
    C = geometry.base_joints
    lam = geometry.arm_angles
    motor_axis = np.stack([np.sin(lam), np.cos(lam), np.zeros(6)], axis=1)  # +theta rotates about it
    # (B - C) x (A - C) . axis > 0: the line C_i A_i lies ahead of the arm in the direction of growing theta
    # (downward), so the knee B_i is on the outer side of that line
    side = np.einsum("nij,ij->ni", np.cross(B - C, A - C), motor_axis)
    assert np.all(side > 0)
    home_tip = arm_tips(geometry, kin.inverse(geometry.home_pose))
    outward = np.stack([np.cos(lam), -np.sin(lam), np.zeros(6)], axis=1)
    assert np.all(np.einsum("ij,ij->i", home_tip - C, outward) > 0), "arms point outward at home"


def test_the_closed_form_agrees_with_root_finding(kin, geometry):
    """Eq. (7)'s closed form against an independent solver of eq. (3) alone (tests/reference.py: Brent's method on
    |B_i(theta) - A_i| = h_i, the root on the knee-out branch), on 100 reachable poses of the workspace box.
    """
    poses = box_poses(geometry, 300, seed=12)
    theta, ok = kin.inverse(poses, valid_mask=True)
    reference = np.array([reference_inverse(geometry, pose) for pose in poses[ok][:100]])
    assert len(reference) == 100
    np.testing.assert_allclose(theta[ok][:100], reference, atol=1e-12)


def test_batch_matches_single(kin, geometry):
    poses = box_poses(geometry, 10000, seed=12)  # large enough for the parallel kernel
    theta, ok = kin.inverse(poses, valid_mask=True)
    for k in np.flatnonzero(ok)[:50]:
        np.testing.assert_array_equal(kin.inverse(poses[k]), theta[k])
    assert np.all(np.isnan(theta[~ok]))
    for k in np.flatnonzero(~ok)[:20]:
        assert not kin.check_workspace(poses[k]).ok


def test_unreachable_pose_names_chain_and_condition(kin, geometry):
    far = np.array(geometry.home_pose)
    far[2] -= 0.2  # 20 cm below home: the arms cannot reach
    with pytest.raises(WorkspaceError) as err:
        kin.inverse(far)
    assert err.value.index is None
    conditions = {v.condition for v in err.value.violations}
    assert "mathematical" in conditions
    assert "chain" in str(err.value) and "eq11" in str(err.value)


def test_batch_error_names_the_row(kin, geometry):
    poses = np.tile(geometry.home_pose, (5, 1))
    poses[3, 2] -= 0.2
    with pytest.raises(WorkspaceError, match=r"pose\[3\]") as err:
        kin.inverse(poses)
    assert err.value.index == 3


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_pose_is_rejected(kin, geometry, bad):
    pose = np.array(geometry.home_pose)
    pose[4] = bad
    with pytest.raises(WorkspaceError, match="finite"):
        kin.inverse(pose)
    theta, ok = kin.inverse(pose, valid_mask=True)
    assert not ok and np.all(np.isnan(theta))


def test_wrong_shape_is_rejected(kin):
    with pytest.raises(ValueError, match=r"shape \(6,\) or \(N, 6\)"):
        kin.inverse(np.zeros(5))


@pytest.mark.parametrize("huge", [1e154, 1e200, -1e300])
def test_huge_finite_pose_is_refused_not_nan(kin, geometry, huge):
    """A pose whose squares overflow (a + b + c turn inf and NaN) is refused as eq. (11)'s, never answered NaN."""
    pose = np.array(geometry.home_pose, dtype=float)
    pose[0] = huge
    with pytest.raises(WorkspaceError, match="eq. 11"):
        kin.inverse(pose)
    status = kin.inverse(pose[None], valid_mask=True)[1]
    assert not status.any()
