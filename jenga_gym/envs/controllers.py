"""The arm's action modes: a controller turns a scaled action into the servos' next joint goal.

panda-gym's ``Robot.set_action`` in this project's terms: the environment scales the action, the
controller maps it to joint angles, and the scene drives the servos there. A new action mode is a
new :class:`Controller` registered in :data:`CONTROLLERS`.
"""

from __future__ import annotations

import numpy as np

from jenga_gym.kinematics import (
    ArmSpec,
    forward_kinematics,
    frame_yaw,
    inverse_kinematics_toward,
    q5_for_heading,
)
from jenga_gym.sim.scene import SceneState

__all__ = ["ACTION_SCALES", "Controller", "JointController", "CartesianController", "CONTROLLERS",
           "make_controller", "GoalPose"]

# Per-step action scales: a full action moves the tool 15 mm (0.36 m/s at 24 Hz) and turns it
# 0.15 rad, or turns each joint 0.05 rad.
ACTION_SCALES = {
    "cartesian": np.array([0.015, 0.015, 0.015, 0.15]),
    "joint": np.full(5, 0.05),
}
# The commanded tool target may lead the measured tool by at most this much (m): a blocked arm
# does not wind up a far-away target.
_MAX_LEAD = 0.04
_MAX_JOINT_LEAD = 0.25  # rad
_Z_MIN = 0.0  # m: the cup face may touch the table
_BISECTIONS = 12  # of the step toward an unreachable target: 2^-12 of a step (< 0.01 mm)


class GoalPose:
    """The tool's position (m) and heading (rad) at the servos' goal, by forward kinematics, computed
    once per goal (the cartesian controller and the observation both read it every step).

    :param spec: the arm
    """

    def __init__(self, spec: ArmSpec):
        self.spec = spec
        self._cached: tuple[np.ndarray, np.ndarray, float] | None = None

    def __call__(self, goal: np.ndarray) -> tuple[np.ndarray, float]:
        """Tool position and heading at joint angles ``goal`` (rad)."""
        cached = self._cached
        if cached is None or not np.array_equal(cached[0], goal):
            T = forward_kinematics(goal, self.spec)
            cached = self._cached = (goal.copy(), T[:3, 3].copy(), frame_yaw(T))
        return cached[1], cached[2]


class Controller:
    """An action mode: ``scale`` (per action component but the suction's) and :meth:`joint_goal`.

    :param spec: the arm
    :param goal_pose: forward kinematics of the goal, shared with the observation
    """

    mode = ""

    def __init__(self, spec: ArmSpec, goal_pose: GoalPose):
        self.spec = spec
        self.goal_pose = goal_pose
        self.scale = ACTION_SCALES[self.mode]
        self._q_min = np.array(spec.q_min)
        self._q_max = np.array(spec.q_max)

    def joint_goal(self, delta: np.ndarray, state: SceneState) -> np.ndarray:
        """The servos' next goal (rad) for the scaled action ``delta`` given the last state read."""
        raise NotImplementedError


class JointController(Controller):
    """Joint goal deltas, the goal kept within 0.25 rad of the measured joints and within their limits."""

    mode = "joint"

    def joint_goal(self, delta: np.ndarray, state: SceneState) -> np.ndarray:
        q = state.q
        lead = np.clip(state.joint_goal + delta - q, -_MAX_JOINT_LEAD, _MAX_JOINT_LEAD)
        return np.clip(q + lead, self._q_min, self._q_max)


class CartesianController(Controller):
    """Tool target deltas (x, y, z, yaw) through the top-down inverse kinematics.

    The new target (the goal's tool pose plus the delta, at most 40 mm ahead of the tool, z >= 0) is
    pulled back along the step to the reachable workspace, and the yaw clipped where q5 would leave
    its limits, so a step never raises for a reachable-but-clipped request.
    """

    mode = "cartesian"

    def joint_goal(self, delta: np.ndarray, state: SceneState) -> np.ndarray:
        target, goal_yaw = self.goal_pose(state.joint_goal)
        tool = state.tool_position
        new = target + delta[:3]
        lead = new - tool
        norm = float(np.linalg.norm(lead))
        if norm > _MAX_LEAD:
            new = tool + lead * (_MAX_LEAD / norm)
        new[2] = max(new[2], _Z_MIN)
        q = inverse_kinematics_toward(target, new, self.spec, _BISECTIONS)
        if q is None:  # the goal itself is off the top-down manifold: stay put (turning only)
            q = state.joint_goal.copy()
        yaw = goal_yaw + delta[3]
        q[4] = q5_for_heading(q[0], yaw, self.spec)
        return q


CONTROLLERS: dict[str, type[Controller]] = {c.mode: c for c in (CartesianController, JointController)}


def make_controller(mode: str, spec: ArmSpec, goal_pose: GoalPose) -> Controller:
    """The controller of action mode ``mode`` (a key of :data:`CONTROLLERS`)."""
    if mode not in CONTROLLERS:
        raise ValueError(f"action_mode must be one of {sorted(CONTROLLERS)}, got {mode!r}")
    return CONTROLLERS[mode](spec, goal_pose)
