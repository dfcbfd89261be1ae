"""The arm in PyBullet, driven like a servo arm: joint position control with speed,
acceleration and torque limits. Its setpoint moves smoothly every physics step, since setpoint
jumps at the control rate give acceleration spikes of over 100 m/s^2 at the tool."""

from __future__ import annotations

import numpy as np
import pybullet as p

from jenga_gym.kinematics import ArmSpec
from jenga_gym.sim.world import World
from jenga_gym.urdf import arm_urdf, urdf_file

__all__ = ["Arm", "SERVO_ACCELERATION"]

TOOL_LINK_INDEX = 5  # PyBullet link index of frame {E} (links 0..4 are link1..link5)
JOINT_INDICES = (0, 1, 2, 3, 4)
SERVO_ACCELERATION = 12.0  # rad/s^2: each servo's acceleration limit (the speed limits are ArmSpec's)


class Arm:
    """The report's arm, fixed to the table at frame {0}.

    :param world: the PyBullet world
    :param spec: the arm
    :param max_acceleration: servo acceleration limit (rad/s^2)
    :param position_gain: PyBullet's position-control gain of the servos
    """

    def __init__(self, world: World, spec: ArmSpec | None = None, max_acceleration: float = SERVO_ACCELERATION,
                 position_gain: float = 0.3):
        self.world = world
        self.spec = spec or ArmSpec()
        self.max_acceleration = max_acceleration
        self.position_gain = position_gain
        self._urdf = str(urdf_file(arm_urdf(self.spec)))
        self._q_min = np.array(self.spec.q_min)
        self._q_max = np.array(self.spec.q_max)
        self._v_max = np.array(self.spec.velocity_limits)
        self._forces = list(self.spec.effort_limits)
        self._gains = [position_gain] * 5
        self._velocity_list = [0.0] * 5
        self.body = -1

    def load(self, q: np.ndarray) -> None:
        """Add the arm to a freshly reset world at configuration q (rad)."""
        c = self.world.client
        self.body = p.loadURDF(self._urdf, (0, 0, 0), useFixedBase=True, physicsClientId=c)
        for j in JOINT_INDICES:
            p.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0, jointDamping=0.05, physicsClientId=c)
        # Servos never sleep. (Bullet would put the arm to sleep after 2 s still, e.g. in the stand test,
        # and its sleep timer would then outlive a reset of a kept world.)
        p.changeDynamics(self.body, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
        self.reset(q)

    def reset(self, q: np.ndarray) -> None:
        q = np.clip(np.asarray(q, dtype=float), self._q_min, self._q_max)
        for j in JOINT_INDICES:
            p.resetJointState(self.body, j, q[j], 0.0, physicsClientId=self.world.client)
        self.setpoint = q.copy()
        self.setpoint_velocity = np.zeros(5)
        self._velocity_list = [0.0] * 5
        self.goal = q.copy()

    def hold(self) -> None:
        """Wake the arm and command its servos to hold the setpoint still (after a reset, so a kept
        arm starts an episode exactly as a freshly loaded one)."""
        p.changeDynamics(self.body, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=self.world.client)
        self._velocity_list = [0.0] * 5
        self.command(self.setpoint.tolist())

    def set_goal(self, q_goal: np.ndarray) -> None:
        """Joint angles to move to (rad), clipped to the joint limits."""
        self.goal = np.clip(q_goal, self._q_min, self._q_max)

    def plan_substeps(self, n: int, dt: float) -> np.ndarray:
        """Advance the setpoint toward the goal for one control step of ``n`` physics steps:
        speed and acceleration limited, slowing down to stop at the goal.

        :return: setpoints for each physics step, n lists of 5 (rad)
        """
        T = n * dt
        s0, v0 = self.setpoint, self.setpoint_velocity
        err = self.goal - s0
        # All joints move together on the line to the goal, so the tool keeps to its path (and
        # stays pointing down) while the servos respect their speed and acceleration limits:
        # the slowest joint sets the pace, which also slows down in time to stop at the goal.
        abs_err = np.abs(err)
        duration = max(T, float(np.max(abs_err / self._v_max)),
                       float(np.max(np.sqrt(2.0 * abs_err / self.max_acceleration))))
        dv = err / duration - v0
        worst, limit = float(np.max(np.abs(dv))), self.max_acceleration * T
        v = v0 + (dv * (limit / worst) if worst > limit else dv)
        steps = s0 + np.outer(np.arange(1, n + 1) * dt, v)
        self.setpoint = steps[-1].copy()
        self.setpoint_velocity = v
        self._velocity_list = v.tolist()
        return steps.tolist()  # lists: PyBullet converts them faster than numpy rows

    def command(self, setpoint: np.ndarray) -> None:
        """Servo targets for the next physics step."""
        p.setJointMotorControlArray(
            self.body, JOINT_INDICES, p.POSITION_CONTROL, targetPositions=setpoint,
            targetVelocities=self._velocity_list, forces=self._forces,
            positionGains=self._gains, physicsClientId=self.world.client,
        )

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Measured joint angles (rad) and speeds (rad/s)."""
        states = p.getJointStates(self.body, JOINT_INDICES, physicsClientId=self.world.client)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def tool_com_pose(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The tool link's centre-of-mass frame in the world (PyBullet's frame for constraints on
        the link): position (m) and quaternion (x, y, z, w)."""
        state = p.getLinkState(self.body, TOOL_LINK_INDEX, computeForwardKinematics=True,
                               physicsClientId=self.world.client)
        return state[0], state[1]

    def tool_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Frame {E} in the world: position (m) and quaternion (x, y, z, w)."""
        state = p.getLinkState(self.body, TOOL_LINK_INDEX, computeForwardKinematics=True,
                               physicsClientId=self.world.client)
        return np.array(state[4]), np.array(state[5])
