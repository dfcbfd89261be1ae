"""The torque each servo holds against gravity, from the URDF's own link masses (PyBullet's inverse
dynamics at rest), with a block in the cup as a point load at the block's centre."""

from __future__ import annotations

import numpy as np
import pybullet as p

from jenga_gym.kinematics import ArmSpec
from jenga_gym.sim.arm import JOINT_INDICES, TOOL_LINK_INDEX
from jenga_gym.urdf import arm_urdf, urdf_file

__all__ = ["static_torques"]


def static_torques(spec: ArmSpec, q: np.ndarray, payload_mass: float = 0.0, payload_below: float = 0.0,
                   gravity: float = 9.81) -> np.ndarray:
    """Joint torques (N m) that hold the arm still at each configuration.

    :param spec: the arm (its URDF is generated from it, masses included)
    :param q: joint angles, shape (5,) or (n, 5) (rad)
    :param payload_mass: mass hanging from the cup (kg), e.g. a block
    :param payload_below: how far below the cup face the payload's centre is (m), e.g. half a block
    :param gravity: (m/s^2)
    :return: torques, the shape of ``q`` (N m); the sign is the one the servo applies
    """
    configurations = np.atleast_2d(np.asarray(q, dtype=float))
    if configurations.shape[-1] != 5 or not np.all(np.isfinite(configurations)):
        raise ValueError(f"q must be finite joint angles of shape (5,) or (n, 5), got shape {np.shape(q)}")
    client = p.connect(p.DIRECT)
    try:
        p.setGravity(0.0, 0.0, -gravity, physicsClientId=client)
        body = p.loadURDF(str(urdf_file(arm_urdf(spec))), (0, 0, 0), useFixedBase=True, physicsClientId=client)
        zeros = [0.0] * len(JOINT_INDICES)
        out = np.empty_like(configurations)
        for row, angles in enumerate(configurations.tolist()):
            for j in JOINT_INDICES:
                p.resetJointState(body, j, angles[j], 0.0, physicsClientId=client)
            tau = np.array(p.calculateInverseDynamics(body, angles, zeros, zeros, physicsClientId=client))
            if payload_mass > 0.0:
                state = p.getLinkState(body, TOOL_LINK_INDEX, computeForwardKinematics=True, physicsClientId=client)
                tip, orientation = np.array(state[4]), state[5]
                point = tip - np.array([0.0, 0.0, payload_below])
                rotation = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)
                # The point in the tool link's own frame: PyBullet 3.2.7's Jacobian takes it there (measured
                # against the moment of a weight by hand, 1e-8 apart; in the centre-of-mass frame, 5e-4).
                local = (rotation.T @ (point - tip)).tolist()
                linear, _ = p.calculateJacobian(body, TOOL_LINK_INDEX, local, angles, zeros, zeros,
                                                physicsClientId=client)
                # The servos hold the payload's weight: tau = -J^T F with F its weight, pointing down.
                tau += np.array(linear).T @ np.array([0.0, 0.0, payload_mass * gravity])
            out[row] = tau
    finally:
        p.disconnect(client)
    return out.reshape(np.shape(q))
