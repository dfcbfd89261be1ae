"""The generated URDF: committed copy is current, and PyBullet's tool pose equals forward kinematics."""

import xml.etree.ElementTree as ET

import numpy as np
import pybullet as p
import pytest

from jenga_gym.kinematics import ArmSpec, chain_frames, forward_kinematics
from jenga_gym.tower import BlockSpec
from jenga_gym.urdf import ARM_LINKS, REPO_URDF_DIR, arm_urdf, block_urdf, urdf_file


def test_committed_urdfs_are_what_the_generator_writes():
    assert (REPO_URDF_DIR / "jenga_arm.urdf").read_text() == arm_urdf(), "run: python -m jenga_gym.urdf"
    assert (REPO_URDF_DIR / "jenga_block.urdf").read_text() == block_urdf()


def test_arm_urdf_declares_limits_masses_and_shapes():
    spec = ArmSpec()
    root = ET.fromstring(arm_urdf(spec))
    joints = [j for j in root.iter("joint") if j.get("type") == "revolute"]
    assert [j.get("name") for j in joints] == [f"joint{i}" for i in range(1, 6)]
    for i, joint in enumerate(joints):
        limit = joint.find("limit")
        assert float(limit.get("lower")) == pytest.approx(spec.q_min[i])
        assert float(limit.get("upper")) == pytest.approx(spec.q_max[i])
        assert float(limit.get("velocity")) > 0 and float(limit.get("effort")) > 0
    links = {link.get("name"): link for link in root.iter("link")}
    assert tuple(links) == ARM_LINKS
    for name, link in links.items():
        mass = float(link.find("inertial/mass").get("value"))
        inertia = link.find("inertial/inertia")
        assert 0.005 < mass < 5.0, name
        ixx, iyy, izz = (float(inertia.get(k)) for k in ("ixx", "iyy", "izz"))
        # Triangle inequality of principal moments: a physically possible body.
        assert ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy, name
        assert link.find("visual/geometry") is not None and link.find("collision/geometry") is not None


def test_block_urdf_mass_and_size():
    b = BlockSpec()
    root = ET.fromstring(block_urdf(b))
    assert float(root.find("link/inertial/mass").get("value")) == pytest.approx(0.016875)
    size = [float(v) for v in root.find("link/collision/geometry/box").get("size").split()]
    assert size == pytest.approx([0.075, 0.025, 0.015])


@pytest.fixture
def bullet():
    client = p.connect(p.DIRECT)
    yield client
    p.disconnect(client)


def _rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> float:
    cos = (np.trace(Ra.T @ Rb) - 1.0) / 2.0
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


@pytest.mark.parametrize("spec", [ArmSpec(), ArmSpec.table2(), ArmSpec(d1=0.12, d2=0.22, d3=0.21, d4=0.08, d5=0.04)])
def test_pybullet_link_poses_equal_forward_kinematics(bullet, spec):
    body = p.loadURDF(str(urdf_file(arm_urdf(spec))), useFixedBase=True, physicsClientId=bullet)
    names = [p.getJointInfo(body, j, physicsClientId=bullet)[12].decode() for j in range(6)]
    assert names == list(ARM_LINKS[1:])
    rng = np.random.default_rng(7)
    qs = rng.uniform(spec.q_min, spec.q_max, size=(200, 5))
    worst_position, worst_angle = 0.0, 0.0
    for q in qs:
        for j in range(5):
            p.resetJointState(body, j, q[j], physicsClientId=bullet)
        frames = chain_frames(q, spec)
        for link in range(6):  # links 1..5 and the tool = DH frames 1..5 and E
            state = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=bullet)
            R = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            worst_position = max(worst_position, np.abs(np.array(state[4]) - frames[link + 1, :3, 3]).max())
            worst_angle = max(worst_angle, _rotation_angle(R, frames[link + 1, :3, :3]))
    assert np.allclose(frames[-1], forward_kinematics(q, spec))
    assert worst_position < 1e-6
    assert worst_angle < 1e-6
