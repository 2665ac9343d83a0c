"""Every link's frame from the arm angles (hexa_panel.link_frames), what the Foxglove view draws the robot with:
composed down the URDF's tree, each rod's far end is the plate's spherical joint A_i, each arm's tip is B_i of
eq. (3), and the frames agree with the URDF's fixed joints.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from hexa_description.paths import urdf_path
from hexa_kinematics import HexaKinematics
from hexa_panel.link_frames import link_transforms


@pytest.fixture(scope="module")
def kin():
    return HexaKinematics()


def in_base(frames: dict, child: str) -> tuple[np.ndarray, Rotation]:
    t = frames[child]
    if t.parent == "base_link":
        return t.translation, t.rotation
    up_t, up_r = in_base(frames, t.parent)
    return up_t + up_r.apply(t.translation), up_r * t.rotation


def test_the_frames_close_every_chain(kin):
    g = kin.geometry
    lo, hi = (np.asarray(b, dtype=float) for b in g.workspace_box)

    @settings(max_examples=60, deadline=None)
    @given(st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6))
    def check(u):
        pose = lo + (hi - lo) * np.asarray(u) * 0.5 + (hi - lo) * 0.25    # the inner half of the box
        theta, ok = kin.inverse(pose, valid_mask=True)
        if not ok:
            return
        frames = {t.child: t for t in link_transforms(kin, theta, pose)}
        plate_t, plate_r = in_base(frames, "plate")
        assert np.abs(plate_t - pose[:3]).max() <= 1e-12
        assert np.abs((plate_r * Rotation.from_euler("ZYX", pose[3:]).inv()).magnitude()) <= 1e-12
        for i in range(6):
            lam, l = g.arm_angles[i], g.arm_lengths[i]
            b_i = g.base_joints[i] + l * np.array([np.cos(lam) * np.cos(theta[i]), -np.sin(lam) * np.cos(theta[i]),
                                                   -np.sin(theta[i])])              # eq. (3)
            fork_t, _ = in_base(frames, f"fork_{i + 1}")
            assert np.linalg.norm(fork_t - b_i) <= 1e-12
            rod_t, rod_r = in_base(frames, f"rod_{i + 1}")
            end = rod_t + rod_r.apply([g.rod_lengths[i], 0.0, 0.0])
            a_i = plate_t + plate_r.apply(np.array(g.plate_joints[i]))
            assert np.linalg.norm(end - a_i) <= 1e-9, (i, np.linalg.norm(end - a_i))

    check()


def test_the_frames_follow_the_urdf_tree_and_its_fixed_joints(kin):
    joints = ET.parse(urdf_path()).getroot().findall("joint")
    parent_of = {j.find("child").get("link"): j.find("parent").get("link") for j in joints}
    origin = {j.find("child").get("link"): [float(v) for v in j.find("origin").get("xyz").split()] for j in joints}
    theta = kin.inverse(np.asarray(kin.geometry.home_pose, dtype=float))
    frames = link_transforms(kin, theta)
    assert {t.child: t.parent for t in frames} == parent_of
    for t in frames:
        if t.child.startswith(("arm_", "fork_")) or t.child in ("ft_sensor", "tool"):
            assert np.allclose(t.translation, origin[t.child], atol=1e-9), t.child
