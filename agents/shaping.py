"""Pace shaping: a potential-based reward that tells a learner, step by step, whether it made time.

The env's sparse reward is −1 per control step until a block is placed, so its return is minus the steps
a build takes; but a critic has to rank two actions by about one step of time-to-go out of a hundred to
learn pace from it. Potential-based shaping (Ng, Harada and Russell 1999) adds

    F(s, s') = γ Φ(s') − Φ(s)

to every reward, which leaves the ranking of policies (the optimal one included) unchanged, and with
Φ(s) = −(a lower bound on the steps still to go) each step's own reward says how much of the remaining
path it covered: about 0 at full speed along the shortest path, −1 standing still, below −1 moving away.

The steps to go (:func:`steps_to_go`) are read from the observation alone: the tool to the block's top and
the block to its slot (or, holding it, the block to its slot), each leg straight at the cartesian action's
limit (15 mm per axis per step; the Chebyshev distance over it), and a leg that would cross the tower
below its top goes round by the tower's edge at the slot's height. Blocks not started yet count
``cycle_steps`` each.

The sparse reward also has a flaw for learning: an episode that ends in a collapse stops the −1s, so
knocking the tower down is the quickest way out. :class:`PaceShaping` makes such an ending worth what
never finishing is worth, ``−1 / (1 − γ)``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from jenga_gym.envs.controllers import ACTION_SCALES
from jenga_gym.envs.observation import obs_field
from jenga_gym.tower import BlockSpec
from jenga_gym.validation import is_finite_number

__all__ = ["FailurePenalty", "PaceShaping", "steps_to_go"]

STEP = float(ACTION_SCALES["cartesian"][0])  # m: the largest tool motion per axis in one control step
TURN = float(ACTION_SCALES["cartesian"][3])  # rad: the largest turn in one control step
HALF_HEIGHT = BlockSpec().height / 2  # m: the cup meets a block this far above its centre
TOWER_RADIUS = 0.06  # m: within this x-y distance of a slot a carried block is over the tower
CLEARANCE = 0.01  # m: a block moves sideways onto the tower only this far above its slot, or higher
AT_SLOT = 0.005  # m: a block let go this close to its slot (per axis) needs no more steps


def _steps(delta: np.ndarray) -> float:
    """Control steps of a straight leg at the action limit: its largest per-axis distance over a step."""
    return float(np.max(np.abs(delta))) / STEP


def _leg(start: np.ndarray, end: np.ndarray, slot: np.ndarray) -> float:
    """Steps from ``start`` to ``end`` (m) keeping out of the tower below its top: a leg from outside the
    tower's radius to inside it that runs lower than the slot goes by the point at that radius, at the
    slot's height plus the clearance (or the inner end's, if higher), on the side it comes from."""
    outer, inner = (start, end) if np.hypot(*(start - slot)[:2]) > np.hypot(*(end - slot)[:2]) else (end, start)
    away = (outer - slot)[:2]
    distance = float(np.hypot(*away))
    crosses = float(np.hypot(*(inner - slot)[:2])) <= TOWER_RADIUS < distance
    if not crosses or min(start[2], end[2]) >= slot[2] + CLEARANCE:
        return _steps(end - start)
    edge = np.array([*(slot[:2] + away * (TOWER_RADIUS / distance)), max(slot[2] + CLEARANCE, inner[2])])
    return _steps(edge - outer) + _steps(inner - edge)


def _half_turn(cos_sin_2: np.ndarray) -> float:
    return float(np.arctan2(cos_sin_2[1], cos_sin_2[0])) / 2.0


def steps_to_go(observation: np.ndarray) -> float:
    """A lower bound on the control steps left to place the observation's block, from the observation
    vector alone (cartesian action limits; see the module's docstring). The grasp and the release take
    one step each; a block let go at its slot needs none."""
    tool = obs_field(observation, "tool_position").astype(np.float64)
    block = obs_field(observation, "block_position").astype(np.float64)
    slot = obs_field(observation, "slot_position").astype(np.float64)
    held = obs_field(observation, "suction_on_held")[1] > 0.5
    turn = abs(np.remainder(_half_turn(obs_field(observation, "slot_yaw_cos_sin_2"))
                            - _half_turn(obs_field(observation, "block_yaw_cos_sin_2")) + np.pi / 2, np.pi)
               - np.pi / 2)
    carry = max(_leg(block, slot, slot), turn / TURN) + 1.0
    if held:
        return carry
    if np.max(np.abs(slot - block)) < AT_SLOT:
        return 0.0  # let go at its slot: it is settling, and counts once it rests
    grasp = block + np.array([0.0, 0.0, HALF_HEIGHT])
    return _leg(tool, grasp, slot) + 1.0 + carry


class PaceShaping(gym.Wrapper):
    """The wrapped env's reward plus ``γ Φ(s') − Φ(s)``, with Φ minus the steps to go; an episode that
    ends (terminated) without success also loses ``γ / (1 − γ)``, as never finishing would.

    ``info`` keeps the env's own reward as ``"env_reward"``, so the sparse return can still be logged.

    :param env: a ``JengaTower-v0`` environment
    :param gamma: the learner's discount, in (0, 1)
    :param cycle_steps: the steps counted for each block not started yet
    """

    def __init__(self, env: gym.Env, gamma: float, cycle_steps: float = 40.0):
        super().__init__(env)
        if not (is_finite_number(gamma) and 0.0 < gamma < 1.0):
            raise ValueError(f"gamma must be in (0, 1), got {gamma!r}")
        if not (is_finite_number(cycle_steps) and cycle_steps >= 0.0):
            raise ValueError(f"cycle_steps must be >= 0, got {cycle_steps!r}")
        self.gamma, self.cycle_steps = float(gamma), float(cycle_steps)
        self._potential, self._placed = 0.0, 0

    def potential(self, observation: np.ndarray, info: dict, block_done: bool) -> float:
        """Φ: minus the steps to go on the observation's block (none once it is placed) and ``cycle_steps``
        for every block after it."""
        left = int(info["blocks_to_place"]) - int(info["blocks_placed"])
        if block_done:
            return -self.cycle_steps * left
        return -(steps_to_go(observation) + self.cycle_steps * max(left - 1, 0))

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._potential = self.potential(obs["observation"], info, block_done=False)
        self._placed = int(info["blocks_placed"])
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        info = {**info, "env_reward": reward}
        before = self._potential
        if terminated:  # Φ is 0 at the end; a failure goes on to -1 every step, for ever
            self._potential = 0.0
            never = 0.0 if info["is_success"] else self.gamma / (1.0 - self.gamma)
            return obs, float(reward - before - never), terminated, truncated, info
        # the step that places a block still observes it; the next block is presented at the next step
        block_done = int(info["blocks_placed"]) > self._placed
        self._placed = int(info["blocks_placed"])
        self._potential = self.potential(obs["observation"], info, block_done)
        return obs, float(reward + self.gamma * self._potential - before), terminated, truncated, info


class FailurePenalty(gym.Wrapper):
    """Takes ``penalty`` off the last reward of an episode that ends without success (a collapse, a disturbed
    tower, or the time limit), so that with the sparse reward no failure is ever quicker than a placement.

    :param env: a ``JengaTower-v0`` environment
    :param penalty: the reward lost, >= 0
    """

    def __init__(self, env: gym.Env, penalty: float):
        super().__init__(env)
        if not (is_finite_number(penalty) and penalty >= 0.0):
            raise ValueError(f"the failure penalty must be a number >= 0, got {penalty!r}")
        self.penalty = float(penalty)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if (terminated or truncated) and not info["is_success"]:
            reward = float(reward) - self.penalty
        return obs, reward, terminated, truncated, info
