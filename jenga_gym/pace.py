"""How fast can this arm build this tower? A lower bound on the control steps per placed block.

A build repeats one cycle per block: grasp the block at the feeder, carry it to its slot, let go, and go
back. Every leg starts and ends at rest: the cup seals on a block lying still, and a block counts as
placed only once it rests. A joint that turns by ``d`` from rest to rest, under its servo's speed limit
``v`` and acceleration limit ``a``, needs at least the time of a bang-bang move, ``2 sqrt(d / a)`` when
``d <= v^2 / a`` and ``d / v + v / a`` otherwise, and a leg lasts at least as long as its slowest joint.
The action modes bound the motion further, since the servos' goal moves at most one action's worth per
control step: 15 mm per axis and 0.15 rad of heading in cartesian mode, 0.05 rad per joint in joint mode
(:data:`jenga_gym.envs.controllers.ACTION_SCALES`).

The carry turns the block from the feeder's heading to its slot's (the cup's heading follows ``q1 - q5``);
on the way back the next grasp may take any heading, so q5 need not turn. The grasp and the release take
a step each (the suction commands); the block's settling steps after the release overlap the way back.
The bound ignores every obstacle (a leg is a straight move, through the tower's top if need be) and the
seal's contact, so a real build can only be slower: it is a floor, not a target.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jenga_gym.envs.controllers import ACTION_SCALES
from jenga_gym.envs.jenga_tower import HOME_TOOL
from jenga_gym.kinematics import ArmSpec, UnreachableError, fold_yaw, inverse_kinematics
from jenga_gym.sim.arm import SERVO_ACCELERATION
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.sim.scene import FeederConfig
from jenga_gym.tower import TowerLayout
from jenga_gym.validation import is_finite_number

__all__ = ["PaceLimit", "move_time", "pace_limit"]

SUCTION_STEPS = 2  # per block: the step whose suction command seals the cup on it, and the one that lets go


def move_time(distance, speed, acceleration: float) -> np.ndarray:
    """The least time (s) to turn a joint by ``distance`` (rad, any sign) from rest to rest, at most
    ``speed`` (rad/s) and ``acceleration`` (rad/s^2) fast; arrays of distances and speeds work entry by entry."""
    d = np.abs(np.asarray(distance, dtype=float))
    v = np.asarray(speed, dtype=float)
    ramp = v * v / acceleration  # the distance of a full speed-up and slow-down
    return np.where(d <= ramp, 2.0 * np.sqrt(d / acceleration), d / v + v / acceleration)


@dataclass(frozen=True)
class PaceLimit:
    """A lower bound on the pace of a whole build.

    :param action_mode: ``"cartesian"``, ``"joint"``, or None (the servos' limits alone)
    :param steps_per_block: the whole build's control steps per placed block, at least
    :param seconds_per_block: the same in simulated seconds
    :param cycle_steps: per slot, in build order, the least steps from the previous release (from home for
        the first block) through this block's: the way to the feeder, the grasp, the carry and the release
    :param control_dt: seconds per control step
    """

    action_mode: str | None
    steps_per_block: float
    seconds_per_block: float
    cycle_steps: tuple[int, ...]
    control_dt: float

    def as_dict(self) -> dict:
        return {"action_mode": self.action_mode, "steps_per_block": self.steps_per_block,
                "seconds_per_block": self.seconds_per_block, "cycle_steps": list(self.cycle_steps),
                "control_dt": self.control_dt}


@dataclass(frozen=True)
class _Pose:
    """A tool pose of the build and its joints q1..q4."""

    tool: np.ndarray
    q: np.ndarray


def _pose(spec: ArmSpec, name: str, position) -> _Pose:
    """The top-down tool at ``position`` on the first elbow branch that reaches it."""
    problem = ""
    for elbow in ("down", "up"):
        try:
            q = inverse_kinematics(tuple(float(v) for v in position), None, elbow=elbow, spec=spec)
            return _Pose(np.asarray(position, dtype=float), q[:4])
        except UnreachableError as exc:
            problem = problem or str(exc)
    raise UnreachableError(f"the pace limit needs the {name} pose, which the arm cannot reach: {problem}")


def _leg_steps(a: _Pose, b: _Pose, turn_q5: float, turn_heading: float, spec: ArmSpec, mode: str | None,
               dt: float, acceleration: float) -> int:
    """The least control steps of one rest-to-rest leg from ``a`` to ``b``."""
    dq = np.append(b.q - a.q, turn_q5)
    steps = float(np.max(move_time(dq, spec.velocity_limits, acceleration))) / dt
    if mode == "joint":
        steps = max(steps, float(np.max(np.abs(dq))) / ACTION_SCALES["joint"][0])
    elif mode == "cartesian":
        scale = ACTION_SCALES["cartesian"]
        steps = max(steps, float(np.max(np.abs(b.tool - a.tool) / scale[:3])), abs(turn_heading) / scale[3])
    return math.ceil(steps - 1e-9)  # (the tolerance keeps an exact whole number of steps whole)


def pace_limit(spec: ArmSpec | None = None, layout: TowerLayout | None = None, feeder: FeederConfig | None = None,
               action_mode: str | None = "cartesian", physics: PhysicsConfig | None = None,
               acceleration: float = SERVO_ACCELERATION) -> PaceLimit:
    """The lower bound on a whole build's steps per block (module docstring), at the feeder's nominal pose.

    :param spec: the arm; default ``ArmSpec()``
    :param layout: the tower; default ``TowerLayout()``
    :param feeder: the pick station; default ``FeederConfig()``
    :param action_mode: ``"cartesian"`` or ``"joint"`` (the env's action bounds too), or None (servos alone)
    :param physics: the control step's source; default ``PhysicsConfig()``
    :param acceleration: every servo's acceleration limit (rad/s^2)
    :raises UnreachableError: a slot, the feeder or home out of the arm's reach
    :raises ValueError: an unknown action mode, or an acceleration that is not a positive number
    """
    if action_mode not in (None, *ACTION_SCALES):
        raise ValueError(f"action_mode must be one of {sorted(ACTION_SCALES)} or None, got {action_mode!r}")
    if not (is_finite_number(acceleration) and acceleration > 0):
        raise ValueError(f"acceleration must be a positive number (rad/s^2), got {acceleration!r}")
    spec, layout, feeder = spec or ArmSpec(), layout or TowerLayout(), feeder or FeederConfig()
    dt = (physics or PhysicsConfig()).control_dt
    leg = dict(spec=spec, mode=action_mode, dt=dt, acceleration=acceleration)
    # The cup on the top face of a block lying flat at the feeder.
    pick = _pose(spec, "feeder", (*feeder.position, layout.block.height))
    previous = _pose(spec, "home", HOME_TOOL)
    cycles = []
    for slot in range(layout.n_blocks):
        position, slot_yaw = layout.slot_pose(*layout.slot_of(slot))
        place = _pose(spec, f"slot {slot}", position)
        turn = float(fold_yaw(slot_yaw - feeder.yaw))  # the block's heading change, by its half-turn symmetry
        turn_q5 = float(fold_yaw((place.q[0] - pick.q[0]) - turn))  # the heading is 90 deg + q1 - q5
        fetch = _leg_steps(previous, pick, 0.0, 0.0, **leg)  # any grasp heading will do: q5 need not turn
        cycles.append(fetch + SUCTION_STEPS + _leg_steps(pick, place, turn_q5, turn, **leg))
        previous = place
    per_block = sum(cycles) / len(cycles)
    return PaceLimit(action_mode, per_block, per_block * dt, tuple(cycles), dt)
