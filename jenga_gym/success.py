"""The success definition, defined once and used by the environment and every evaluation.

A block is *placed* when it rests (speed < 5 mm/s) unheld in its slot within 5 mm in x-y, 3 mm
in z and 5 deg in yaw, and no other block of the tower moved more than 5 mm while it was
handled. The tower is *built* when all its blocks are placed and it then stands for 2 s with
every block dynamic. Any tower block more than 20 mm from its slot is a *collapse*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jenga_gym.kinematics import fold_yaw

__all__ = ["SuccessCriteria", "CRITERIA", "block_yaw", "yaw_error", "placement_errors", "goal_errors"]


@dataclass(frozen=True)
class SuccessCriteria:
    """Tolerances of the success definition in docs/physics.md (SI units)."""

    xy_tolerance: float = 0.005
    z_tolerance: float = 0.003
    yaw_tolerance: float = math.radians(5.0)
    rest_speed: float = 0.005
    disturbance_tolerance: float = 0.005
    collapse_distance: float = 0.020
    stand_time: float = 2.0
    rest_after_steps: int = 3  # control steps a block must have been unheld before it counts as resting

    def within(self, xy: np.ndarray, z: np.ndarray, yaw: np.ndarray) -> np.ndarray:
        return ((np.asarray(xy) < self.xy_tolerance) & (np.abs(z) < self.z_tolerance)
                & (np.asarray(yaw) < self.yaw_tolerance))


CRITERIA = SuccessCriteria()


def block_yaw(quaternions: np.ndarray) -> np.ndarray:
    """Heading of the long axis (local x) of blocks with quaternions (..., 4) (x, y, z, w) (rad).

    One quaternion (an array of shape (4,)) takes a scalar path: the same operations, so the same
    result to the last bit, without the array handling's per-call overhead (the environment runs
    it every step).
    """
    if type(quaternions) is np.ndarray and quaternions.shape == (4,):
        x, y, z, w = quaternions.tolist()
    else:
        x, y, z, w = np.moveaxis(np.asarray(quaternions, dtype=float), -1, 0)
    r00 = 1.0 - 2.0 * (y * y + z * z)
    r10 = 2.0 * (x * y + z * w)
    return np.arctan2(r10, r00)


def yaw_error(yaw_a, yaw_b) -> np.ndarray:
    """Unsigned heading difference of two blocks, using their half-turn symmetry: in [0, pi/2]."""
    return np.abs(fold_yaw(np.asarray(yaw_a) - np.asarray(yaw_b)))


def placement_errors(position: np.ndarray, quaternion: np.ndarray, slot_center: np.ndarray,
                     slot_yaw: float) -> tuple[float, float, float]:
    """(x-y distance (m), signed z error (m), yaw error (rad)) of a block from its slot."""
    d = np.asarray(position) - np.asarray(slot_center)
    return float(np.hypot(d[0], d[1])), float(d[2]), float(yaw_error(block_yaw(quaternion), slot_yaw))


def goal_errors(achieved: np.ndarray, desired: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Errors between goal vectors ``(x, y, z, cos 2 yaw, sin 2 yaw)`` of shape (..., 5).

    The doubled angle makes a half-turned block the same goal.

    :return: x-y distance (m), z error (m), yaw error (rad), each of shape (...)
    """
    a, d = np.asarray(achieved, dtype=float), np.asarray(desired, dtype=float)
    diff = a[..., :3] - d[..., :3]
    cross = a[..., 4] * d[..., 3] - a[..., 3] * d[..., 4]
    dot = a[..., 3] * d[..., 3] + a[..., 4] * d[..., 4]
    return np.hypot(diff[..., 0], diff[..., 1]), diff[..., 2], 0.5 * np.abs(np.arctan2(cross, dot))
