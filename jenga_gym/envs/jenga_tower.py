"""``JengaTower-v0``: the report's arm picks blocks from a feeder and builds the Jenga tower."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from jenga_gym.kinematics import (
    ArmSpec,
    UnreachableError,
    dh_table,
    frame_yaw,
    inverse_kinematics,
    q5_for_heading,
)
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.sim.scene import FeederConfig, JengaScene
from jenga_gym.success import CRITERIA, goal_errors, placement_errors
from jenga_gym.tower import TowerLayout

__all__ = ["JengaTowerEnv", "OBSERVATION_LAYOUT", "OBSERVATION_SLICES", "ACTION_SCALES", "obs_field"]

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
_HOME_TOOL = (-0.09, 0.24, 0.30)  # m: above, between the feeder and the tower
# ~8.3 s at 24 Hz; the scripted expert takes ~100 steps per block (~111 over the whole build, results/)
_STEPS_PER_BLOCK = 200
_MAX_REWARD_WEIGHT = 100.0  # the dense reward's weights are in [0, this]
_TOP_SLOTS = 6  # the target's layer and the one below it, as seen in the observation

OBSERVATION_LAYOUT: tuple[tuple[str, int], ...] = (
    ("joint_angles", 5),
    ("joint_velocities", 5),
    ("joint_goal", 5),
    ("tool_position", 3),
    ("tool_yaw_cos_sin", 2),
    ("target_tool_position", 3),
    ("target_tool_yaw_cos_sin", 2),
    ("suction_on_held", 2),
    ("block_position", 3),
    ("block_yaw_cos_sin_2", 2),
    ("block_up_z", 1),
    ("block_velocity", 3),
    ("block_minus_tool", 3),
    ("block_yaw_in_tool_cos_sin_2", 2),
    ("slot_position", 3),
    ("slot_yaw_cos_sin_2", 2),
    ("slot_minus_block", 3),
    ("tower_top", 4 * _TOP_SLOTS),
)
OBSERVATION_SLICES: dict[str, slice] = {}  # field name -> its slice of the observation vector
_offset = 0
for _name, _size in OBSERVATION_LAYOUT:
    OBSERVATION_SLICES[_name] = slice(_offset, _offset + _size)
    _offset += _size
OBS_SIZE = _offset
GOAL_SIZE = 6  # x, y, z (m), cos 2 yaw, sin 2 yaw, settled (1 when unheld and resting, tower undisturbed)


def obs_field(observation: np.ndarray, name: str) -> np.ndarray:
    """One named field of an ``observation`` vector (see ``OBSERVATION_LAYOUT``)."""
    return np.asarray(observation)[..., OBSERVATION_SLICES[name]]


def _row_norms(vectors: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(vectors, axis=1)`` (the same reduction, so the same bits) without its checks."""
    return np.sqrt(np.add.reduce(vectors * vectors, axis=1))


def _quat_yaw(quat) -> float:
    """``success.block_yaw`` of one quaternion (x, y, z, w), in scalar arithmetic (the same operations,
    the same result to the last bit, without numpy's per-call overhead)."""
    x, y, z, w = quat
    return float(np.arctan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z)))


class _GoalKinematics:
    """Forward kinematics of one joint configuration: ``kinematics.forward_kinematics`` with its
    DH matrices built from Python floats (the same operations and matrix products, so the same
    result to the last bit, at a fraction of the per-call cost of the batched version).

    :param spec: the arm
    """

    def __init__(self, spec: ArmSpec):
        table = dh_table(spec)
        self._rows = []
        for a, alpha, d, offset in table.tolist():
            ca, sa = round(math.cos(alpha), 15), round(math.sin(alpha), 15)  # as kinematics snaps them
            self._rows.append((a, ca, sa, -sa * d, ca * d, offset))

    def tool_pose(self, q: np.ndarray) -> tuple[np.ndarray, float]:
        """Tool position (m) and heading (rad) at joint angles ``q``."""
        current = np.eye(4)
        cos, sin = math.cos, math.sin
        for (a, ca, sa, y, z, offset), qi in zip(self._rows, [*q.tolist(), 0.0], strict=True):
            theta = qi + offset
            ct, st = cos(theta), sin(theta)
            current = current @ np.array([[ct, -st, 0.0, a], [st * ca, ct * ca, -sa, y],
                                          [st * sa, ct * sa, ca, z], [0.0, 0.0, 0.0, 1.0]])
        return current[:3, 3].copy(), frame_yaw(current)


class JengaTowerEnv(gym.Env):
    """The 5-DOF arm of the kinematics report builds a Jenga tower in PyBullet.

    Blocks arrive one at a time at a feeder on the table; the arm picks each with a suction
    cup and places it in the next slot of the tower (18 layers of 3, alternating 90 deg).

    **Action space** ``Box(-1, 1)``; out-of-range values are clipped, NaN/inf raise ``ValueError``.

    ============  =====  =========================================  ==================
    action_mode   index  meaning                                    scale of +-1
    ============  =====  =========================================  ==================
    cartesian     0-2    tool target x, y, z delta                  15 mm per step
    cartesian     3      tool yaw delta                             0.15 rad per step
    cartesian     4      suction on if > 0                          -
    joint         0-4    joint goal delta q1..q5                    0.05 rad per step
    joint         5      suction on if > 0                          -
    ============  =====  =========================================  ==================

    In cartesian mode the new tool target (the previous one plus the delta, at most 40 mm ahead
    of the tool, z >= 0) goes through the analytic top-down inverse kinematics; a target out of
    reach is pulled back along the step to the reachable workspace, and the yaw is clipped where
    q5 would leave its limits, so a step never raises for a reachable-but-clipped request.

    **Observation space** ``Dict``: ``observation`` ``Box(73,)``, ``achieved_goal`` and
    ``desired_goal`` ``Box(6,)`` (Gymnasium-Robotics goal convention).

    ============================  ====  ===================================================
    observation field             size  meaning (SI units, world frame = arm base frame {0})
    ============================  ====  ===================================================
    joint_angles, _velocities     5+5   q1..q5 (rad), their speeds (rad/s)
    joint_goal                    5     the servos' commanded goal (rad)
    tool_position, tool_yaw       3+2   tool tip (m); heading as cos, sin
    target_tool_position, _yaw    3+2   forward kinematics of the joint goal
    suction_on_held               2     vacuum on, a block held (0/1)
    block_position                3     current block's centre (m)
    block_yaw_cos_sin_2           2     cos, sin of twice its heading (half-turn symmetric)
    block_up_z                    1     z of its up axis: 1 when flat
    block_velocity                3     (m/s)
    block_minus_tool              3     block centre relative to the tool tip (m)
    block_yaw_in_tool_cos_sin_2   2     twice the block's heading relative to the tool
    slot_position, slot_yaw       3+2   target slot's block centre (m), doubled heading
    slot_minus_block              3     (m)
    tower_top                     24    6 slots (target layer, layer below) x (filled,
                                        dx, dy, dz of the block from its slot (m))
    ============================  ====  ===================================================

    ``achieved_goal`` is the current block's ``(x, y, z, cos 2 yaw, sin 2 yaw, settled)`` with
    ``settled`` 1 when it is unheld and at rest and no other tower block moved > 5 mm;
    ``desired_goal`` is its slot's, with ``settled`` 1.

    **Rewards** (``compute_reward(achieved_goal, desired_goal, info)`` equals the step's reward,
    vectorised, so ``HerReplayBuffer`` works; the sparse reward needs nothing from ``info``). A
    block *counts* when it is within 5 mm x-y, 3 mm z and 5 deg yaw of the goal, and settled
    when the goal asks for it:

    - ``"sparse"``: 0 when the block counts, else -1.
    - ``"dense"``: ``-|p_block - p_goal| - dense_yaw_weight yaw_error - dense_reach_weight reach``
      plus 1 when the block counts (m, rad, m; the yaw error is half-turn symmetric, in
      [0, 90 deg]); ``reach`` is the tool's distance to the block's top while the block is not
      held, 0 while it is.

    ``info`` (of every step, and of the reset) holds the reward's terms, which add up to it:

    ===============  ==========================  =================================
    info key         sparse                      dense
    ===============  ==========================  =================================
    reward_distance  0                           ``-|p_block - p_goal|``
    reward_yaw       0                           ``-dense_yaw_weight yaw_error``
    reward_reach     0                           ``-dense_reach_weight reach``
    reward_placed    0 when it counts, else -1   1 when it counts, else 0
    ===============  ==========================  =================================

    **Starting state** (``reset(seed, options)``). The PyBullet world and the arm are made at the
    first reset and kept (``PhysicsConfig.keep_world``, on in every preset): each reset removes every
    block and the table, makes the table and the start layers' blocks anew (in one batched call), and
    puts the arm's joints, servo command, the suction and the solver settings back to their start;
    with ``keep_world`` off every reset builds a fresh world. Either way the reset world is the same
    whatever ran before, so an episode depends only on the arguments, the seed and the options:

    - the arm at its home pose, at rest: the tool pointing down 0.30 m above the table at
      (-0.09, 0.24) m, between the feeder and the tower, q5 = 0; the vacuum off;
    - the tower's first ``start_layers`` layers built (``"random"``: uniform over the layers that
      leave room for the episode's blocks; ``options={"start_layers": k}`` overrides it for one
      episode), each block up to 0.3 mm off its slot in x-y and 0.3 deg in yaw, settled for 0.05 s;
    - the episode's first block lying flat at the feeder (by default centre (-0.25, 0.25) m, long
      axis pointing at the arm's base) with uniform jitter of up to ``jitter_xy`` (10 mm) in x and
      y and ``jitter_yaw`` (15 deg) in yaw. Each later block of the episode arrives there the same
      way at the start of the step after its predecessor was placed;
    - with probability ``start_held`` (``options={"start_held": True}`` always, ``False`` never)
      the block starts in the cup instead, 2-6 cm above its slot (lower where the arm cannot reach
      that high), up to 2 cm off in x-y and 10 deg in yaw, the cup turned up to 45 deg on it, and
      the arm at that pose instead of the home pose;
    - every random draw comes from ``np_random``, seeded by ``reset(seed=...)``, in this order: the
      start layers (when random), the built blocks' offsets, the ``start_held`` draw (unless the
      option decides), then the feeder jitter or the held pose. The same seed gives the same episode.

    **Termination**: all the episode's blocks placed (and, when that completes the 54-block
    tower, the tower standing for 2 s with every block dynamic), or a collapse (a tower block
    > 20 mm from its slot). **Truncation**: after ``steps_per_block x blocks_per_episode`` steps
    (``gym.make``'s own ``max_episode_steps`` adds a TimeLimit, which can only shorten that).

    **Arguments**

    ====================  ===========================================================
    action_mode           ``"cartesian"`` (default) or ``"joint"``
    blocks_per_episode    1 (the placement skill, default) .. 54 (the whole build)
    start_layers          layers built and settled at reset: int, or ``"random"``
                          (uniform over those leaving room for the episode's blocks)
    reward_type           ``"sparse"`` (default) or ``"dense"``
    render_mode           ``None``, ``"rgb_array"`` or ``"human"`` (PyBullet GUI)
    feeder_jitter_xy      shorthand replacing ``feeder``'s ``jitter_xy``: position jitter
                          half-width (m) in [0, 0.03]; default None: the feeder's (0.01)
    feeder_jitter_yaw     shorthand replacing ``feeder``'s ``jitter_yaw``: yaw jitter
                          half-width (rad) in [0, 45 deg]; default None: the feeder's (15 deg)
    physics               ``"fast"`` (default), ``"full"``, ``"precise"``, a ``PhysicsConfig``
                          or a dict of its fields
    steps_per_block       time limit per block of the episode, default 200 (8.3 s)
    start_held            curriculum: probability that an episode starts with its first block
                          already in the cup, 2-6 cm above its slot (default 0: from the feeder;
                          ``reset(options={"start_held": True})`` forces it)
    render_size           (width, height) of ``rgb_array`` frames, default (480, 480)
    spec                  the arm, default ``ArmSpec()``
    layout                the tower, default ``TowerLayout()``
    feeder                the pick station, configured like ``physics``: ``None`` (default
                          ``FeederConfig()``), a ``FeederConfig`` or a dict of its fields
                          (``position``, ``yaw``, ``jitter_xy``, ``jitter_yaw``; m and rad)
    dense_yaw_weight      dense reward lost per rad of yaw error, in [0, 100], default 0.01
    dense_reach_weight    dense reward lost per m of reach, in [0, 100], default 0.5
    ====================  ===========================================================

    Every argument but ``spec`` and ``layout`` has a JSON form (a string, a number, a list or a
    dict of fields), so the ``EnvSpec`` of a ``gym.make`` round-trips through JSON and rl-zoo's
    ``env_kwargs`` reach every setting; ``PhysicsConfig`` and ``FeederConfig`` objects are for
    Python callers.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 24}

    def __init__(
        self,
        action_mode: str = "cartesian",
        blocks_per_episode: int = 1,
        start_layers: int | str = "random",
        reward_type: str = "sparse",
        render_mode: str | None = None,
        feeder_jitter_xy: float | None = None,
        feeder_jitter_yaw: float | None = None,
        physics: str | PhysicsConfig | dict[str, Any] = "fast",
        steps_per_block: int = _STEPS_PER_BLOCK,
        start_held: float = 0.0,
        render_size: tuple[int, int] = (480, 480),
        spec: ArmSpec | None = None,
        layout: TowerLayout | None = None,
        *,
        feeder: FeederConfig | dict[str, Any] | None = None,
        dense_yaw_weight: float = 0.01,
        dense_reach_weight: float = 0.5,
    ):
        if action_mode not in ACTION_SCALES:
            raise ValueError(f"action_mode must be one of {sorted(ACTION_SCALES)}, got {action_mode!r}")
        if reward_type not in ("sparse", "dense"):
            raise ValueError(f"reward_type must be 'sparse' or 'dense', got {reward_type!r}")
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}")
        self.layout = layout or TowerLayout()
        n = self.layout.n_blocks
        if not _int_in(blocks_per_episode, 1, n):
            raise ValueError(f"blocks_per_episode must be an int in [1, {n}], got {blocks_per_episode!r}")
        max_layers = (n - blocks_per_episode) // self.layout.blocks_per_layer
        if start_layers != "random" and not _int_in(start_layers, 0, max_layers):
            raise ValueError(
                f"start_layers must be 'random' or an int in [0, {max_layers}] for blocks_per_episode="
                f"{blocks_per_episode}, got {start_layers!r}"
            )
        if not _int_in(steps_per_block, 1, 100_000):
            raise ValueError(f"steps_per_block must be an int in [1, 100000], got {steps_per_block!r}")
        if not (len(render_size) == 2 and all(_int_in(v, 16, 4096) for v in render_size)):
            raise ValueError(f"render_size must be (width, height) with ints in [16, 4096], got {render_size!r}")
        if not _number_in(start_held, 0.0, 1.0):
            raise ValueError(f"start_held must be a probability in [0, 1], got {start_held!r}")
        for name, weight in (("dense_yaw_weight", dense_yaw_weight), ("dense_reach_weight", dense_reach_weight)):
            if not _number_in(weight, 0.0, _MAX_REWARD_WEIGHT):
                raise ValueError(f"{name} must be a number in [0, {_MAX_REWARD_WEIGHT:g}], got {weight!r}")
        self.start_held = float(start_held)
        self.dense_yaw_weight = float(dense_yaw_weight)
        self.dense_reach_weight = float(dense_reach_weight)
        if isinstance(physics, str):
            physics = PhysicsConfig.preset(physics)
        else:
            physics = _config(physics, PhysicsConfig, "physics",
                              "'fast', 'full', 'precise' or a PhysicsConfig (or a dict of its fields)")
        feeder = FeederConfig() if feeder is None else _config(
            feeder, FeederConfig, "feeder", "None, a FeederConfig or a dict of its fields")
        jitter = {"jitter_xy": feeder_jitter_xy, "jitter_yaw": feeder_jitter_yaw}
        feeder = dataclasses.replace(feeder, **{k: v for k, v in jitter.items() if v is not None})
        self.action_mode = action_mode
        self.blocks_per_episode = int(blocks_per_episode)
        self.start_layers = start_layers
        self.max_start_layers = max_layers
        self.reward_type = reward_type
        self.render_mode = render_mode
        self.render_size = tuple(int(v) for v in render_size)
        self.max_episode_steps = int(steps_per_block) * self.blocks_per_episode
        self.spec_arm = spec or ArmSpec()
        self.criteria = CRITERIA
        # The scene refreezes the tower once every block is slower than the success definition's rest speed.
        self.scene = JengaScene(self.spec_arm, self.layout, physics, feeder, gui=render_mode == "human",
                                rest_speed=self.criteria.rest_speed)
        self.home_q = inverse_kinematics(_HOME_TOOL, None, spec=self.spec_arm)
        self._scale = ACTION_SCALES[action_mode]
        self._q_min = np.array(self.spec_arm.q_min)
        self._q_max = np.array(self.spec_arm.q_max)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(self._scale) + 1,), dtype=np.float32)
        goal_box = spaces.Box(-np.inf, np.inf, shape=(GOAL_SIZE,), dtype=np.float32)
        self.observation_space = spaces.Dict(
            {
                "observation": spaces.Box(-np.inf, np.inf, shape=(OBS_SIZE,), dtype=np.float32),
                "achieved_goal": goal_box,
                "desired_goal": goal_box,
            }
        )
        positions, _ = self.layout.all_slot_poses()
        self._slot_centres = positions - np.array([0.0, 0.0, self.layout.block.height / 2])
        self._slot_block: dict[int, int] = {}
        self._goal_cache: tuple[np.ndarray, np.ndarray, float] | None = None
        self._goal_kinematics = _GoalKinematics(self.spec_arm)
        self._reset_done = False

    # -- Gymnasium API --------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        rng = self.np_random
        options = options or {}
        layers = options.get("start_layers", self.start_layers)
        if layers == "random":
            layers = int(rng.integers(0, self.max_start_layers + 1))
        elif not _int_in(layers, 0, self.max_start_layers):
            raise ValueError(
                f"options['start_layers'] must be 'random' or an int in [0, {self.max_start_layers}], got {layers!r}")
        self.layers_at_start = int(layers)
        built = self.layers_at_start * self.layout.blocks_per_layer
        self.scene.reset(rng, built, self.home_q)
        self._slot_block = {slot: slot for slot in range(built)}
        self._episode_slots = list(range(built, built + self.blocks_per_episode))
        self._placed: list[dict[str, float]] = []
        self._steps = 0
        self._tower_stood: bool | None = None
        self._next_block_pending = False
        held = options.get("start_held", None)
        held = bool(rng.random() < self.start_held) if held is None else bool(held)
        self._start_block(rng, held=held)
        self._reset_done = True
        self._read_state()
        judged = self._judge()
        obs = self._observation(judged["block_settled"])
        info = self._info(judged)
        self._add_reward_terms(obs, info)  # the reset's info has the step's keys
        return obs, info

    def step(self, action):
        if not self._reset_done:
            raise RuntimeError("call reset() before step()")
        action = np.asarray(action, dtype=np.float64)
        if action.shape != self.action_space.shape:
            raise ValueError(f"action must have shape {self.action_space.shape}, got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action must be finite (no NaN or inf), got {action.tolist()}")
        action = np.clip(action, -1.0, 1.0)
        if self._next_block_pending:
            self._next_block_pending = False
            self._start_block(self.np_random)
        q_goal = self._joint_goal(action[:-1] * self._scale)
        self.scene.step(q_goal, bool(action[-1] > 0.0))
        self._steps += 1
        self._read_state()
        judged = self._judge()
        terminated = False
        if judged["collapsed"]:
            terminated = True
        elif judged["placed"]:
            self._slot_block[self._slot] = self._block
            self.scene.add_to_tower(self._block)
            self._placed.append(judged["errors"])
            if len(self._placed) < self.blocks_per_episode:
                # This step still reports the placed block (its reward is the placement's); the
                # feeder presents the next one at the start of the next step.
                self._next_block_pending = True
            else:
                terminated = True
                if self._episode_slots[-1] == self.layout.n_blocks - 1:
                    self._tower_stood = self._stand_test()
        truncated = not terminated and self._steps >= self.max_episode_steps
        obs = self._observation(judged["block_settled"])
        info = self._info(judged)
        reward = self._add_reward_terms(obs, info)
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray | float:
        """Reward of reaching ``achieved_goal`` when ``desired_goal`` was asked, vectorised over a
        leading batch (``info`` a dict, or a sequence of dicts as HerReplayBuffer passes)."""
        reward = _total(self._reward_terms(achieved_goal, desired_goal, info))
        return reward if np.ndim(reward) else float(reward)

    def _reward_terms(self, achieved_goal, desired_goal, info) -> dict[str, np.ndarray]:
        """The reward's terms (the ``reward_*`` keys of ``info``), vectorised like ``compute_reward``."""
        achieved_goal, desired_goal = np.asarray(achieved_goal), np.asarray(desired_goal)
        xy, z, yaw = goal_errors(achieved_goal, desired_goal)
        # A goal asking for a settled block needs one; a relabelled goal of a held block does not.
        settled = (achieved_goal[..., 5] >= 0.5) | (desired_goal[..., 5] < 0.5)
        counts = (self.criteria.within(xy, z, yaw) & settled).astype(np.float64)
        if self.reward_type == "sparse":
            zero = np.zeros_like(counts)
            return {"reward_distance": zero, "reward_yaw": zero, "reward_reach": zero, "reward_placed": counts - 1.0}
        reach = _info_field(info, "reach_distance", np.shape(xy))
        return {
            "reward_distance": -np.sqrt(xy * xy + z * z),
            "reward_yaw": -(self.dense_yaw_weight * yaw),
            "reward_reach": -(self.dense_reach_weight * reach),
            "reward_placed": counts,
        }

    def _add_reward_terms(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> float:
        """Put the reward's terms for ``obs`` into ``info``. :return: the reward, as ``compute_reward`` has it"""
        terms = self._reward_terms(obs["achieved_goal"], obs["desired_goal"], info)
        info.update({key: float(value) for key, value in terms.items()})
        return float(_total(terms))

    def render(self):
        if self.render_mode == "rgb_array":
            return self.scene.world.render(*self.render_size)
        return None

    def close(self) -> None:
        self.scene.close()

    # -- episode logic --------------------------------------------------------------------
    def _start_block(self, rng: np.random.Generator, held: bool = False) -> None:
        """The feeder presents the block for the next slot of the episode (or, for the
        ``start_held`` curriculum, the episode starts with it in the cup above its slot)."""
        self._slot = self._episode_slots[len(self._placed)]
        self._slot_center = self._slot_centres[self._slot]
        self._slot_yaw = self.layout.layer_yaw(self._slot // self.layout.blocks_per_layer)
        self._block = self._block_in_cup(rng) if held else self.scene.present_block(rng)
        positions, _ = self.scene.blocks.poses()
        self._reference = positions[: self._block].copy()  # the tower before this block is handled
        self._unheld_steps = 0

    def _block_in_cup(self, rng: np.random.Generator) -> int:
        """A held block 2-6 cm above its slot (less where the arm cannot reach so high), up to 2 cm
        off in x-y and 10 deg in yaw."""
        top = self._slot_center + np.array([0.0, 0.0, self.layout.block.height])
        tool = top + np.concatenate([rng.uniform(-0.02, 0.02, 2), [rng.uniform(0.02, 0.06)]])
        block_yaw = self._slot_yaw + rng.uniform(-1.0, 1.0) * math.radians(10)
        grasp = rng.uniform(-1.0, 1.0) * math.pi / 4  # the tool's heading relative to the block
        while True:  # over the top layers the arm cannot reach 6 cm up: come down until it can
            try:
                q = inverse_kinematics(tuple(tool), block_yaw + grasp, spec=self.spec_arm)  # q5 folded
                break
            except UnreachableError:
                if tool[2] <= top[2] + 0.01:
                    raise
                tool[2] -= 0.005
        return self.scene.present_block_in_cup(q, block_yaw)

    def _read_state(self) -> None:
        scene = self.scene
        self._q, self._qd = scene.arm.joint_state()
        self._tool_pos, tool_quat = scene.arm.tool_pose()
        self._tool_yaw = _quat_yaw(tool_quat)
        self._positions, self._quats = scene.blocks.poses()
        v, _ = scene.blocks.velocities([self._block])
        self._block_velocity = v[0]
        held = scene.suction.held == self._block
        self._unheld_steps = 0 if held else self._unheld_steps + 1

    def _judge(self) -> dict[str, Any]:
        """Placement of the current block and the state of the tower, per the success definition."""
        c = self.criteria
        pos = self._positions[self._block]
        xy, z, yaw = placement_errors(pos, self._quats[self._block], self._slot_center, self._slot_yaw)
        moved = _row_norms(self._positions[: self._block] - self._reference)
        disturbance = float(moved.max()) if moved.size else 0.0
        slots = list(self._slot_block)
        if slots:
            tower = [self._slot_block[s] for s in slots]
            drift = float(_row_norms(self._positions[tower] - self._slot_centres[slots]).max())
        else:
            drift = 0.0
        at_rest = float(np.linalg.norm(self._block_velocity)) < c.rest_speed
        settled = self._unheld_steps >= c.release_steps and at_rest and disturbance <= c.disturbance_tolerance
        within = bool(c.within(xy, z, yaw))
        if self.scene.suction.held == self._block:
            reach = 0.0
        else:
            top = pos + np.array([0.0, 0.0, self.layout.block.height / 2])
            reach = float(np.linalg.norm(top - self._tool_pos))
        return {
            "placed": within and settled,
            "block_settled": settled,
            "collapsed": drift > c.collapse_distance or disturbance > c.collapse_distance,
            "errors": {"xy": xy, "z": z, "yaw": yaw},
            "disturbance": disturbance,
            "tower_drift": drift,
            "reach_distance": reach,
        }

    def _stand_test(self) -> bool:
        """The finished tower stands for ``stand_time`` s with every block dynamic."""
        before, _ = self.scene.blocks.poses()
        self.scene.stand(self.criteria.stand_time)
        after, quats = self.scene.blocks.poses()
        tower = [self._slot_block[s] for s in range(self.layout.n_blocks)]
        moved = np.linalg.norm(after[tower] - before[tower], axis=1).max()
        off = np.linalg.norm(after[tower] - self._slot_centres, axis=1).max()
        self._positions, self._quats = after, quats
        return bool(moved <= self.criteria.disturbance_tolerance and off <= self.criteria.collapse_distance)

    def _info(self, judged: dict[str, Any]) -> dict[str, Any]:
        n_placed = len(self._placed)
        done = n_placed == self.blocks_per_episode
        success = done and (self._tower_stood is not False)
        return {
            "is_success": bool(success),
            "blocks_placed": n_placed,
            "blocks_to_place": self.blocks_per_episode,
            "slot": self._slot,
            "placement_errors": list(self._placed),
            "block_xy_error": judged["errors"]["xy"],
            "block_z_error": judged["errors"]["z"],
            "block_yaw_error": judged["errors"]["yaw"],
            "block_settled": bool(judged["block_settled"]),
            "block_held": self.scene.suction.held == self._block,
            "reach_distance": judged["reach_distance"],
            "disturbance": judged["disturbance"],
            "tower_drift": judged["tower_drift"],
            "collapsed": bool(judged["collapsed"]),
            "tower_stood": self._tower_stood,
            "start_layers": self.layers_at_start,
            "sim_time": self.scene.world.sim_time,
        }

    # -- actions and observations ---------------------------------------------------------
    def _joint_goal(self, delta: np.ndarray) -> np.ndarray:
        goal = self.scene.arm.goal
        if self.action_mode == "joint":
            lead = np.clip(goal + delta - self._q, -_MAX_JOINT_LEAD, _MAX_JOINT_LEAD)
            return np.clip(self._q + lead, self._q_min, self._q_max)
        target, goal_yaw = self._goal_pose()
        new = target + delta[:3]
        lead = new - self._tool_pos
        norm = float(np.linalg.norm(lead))
        if norm > _MAX_LEAD:
            new = self._tool_pos + lead * (_MAX_LEAD / norm)
        new[2] = max(new[2], _Z_MIN)
        q = self._reachable_q(target, new)
        yaw = goal_yaw + delta[3]
        q[4] = q5_for_heading(q[0], yaw, self.spec_arm)
        return q

    def _goal_pose(self) -> tuple[np.ndarray, float]:
        """Tool position and heading at the servos' goal (forward kinematics, cached per goal)."""
        goal = self.scene.arm.goal
        cached = self._goal_cache
        if cached is None or not np.array_equal(cached[0], goal):
            position, yaw = self._goal_kinematics.tool_pose(goal)
            cached = self._goal_cache = (goal.copy(), position, yaw)
        return cached[1], cached[2]

    def _reachable_q(self, start: np.ndarray, end: np.ndarray) -> np.ndarray:
        """Top-down IK of ``end``, or of the last reachable point on the segment from ``start``."""
        q = self._ik_or_none(end)
        if q is not None:
            return q
        lo, hi = 0.0, 1.0
        best = self._ik_or_none(start)
        if best is None:  # the goal itself is off the top-down manifold: stay put
            return self.scene.arm.goal.copy()
        for _ in range(12):
            mid = 0.5 * (lo + hi)
            q = self._ik_or_none(start + mid * (end - start))
            if q is None:
                hi = mid
            else:
                lo, best = mid, q
        return best

    def _ik_or_none(self, position: np.ndarray) -> np.ndarray | None:
        try:
            return inverse_kinematics(position, None, spec=self.spec_arm)
        except UnreachableError:
            return None

    def _observation(self, settled: bool) -> dict[str, np.ndarray]:
        b = self._block
        pos, quat = self._positions[b], self._quats[b]
        byaw = _quat_yaw(quat)
        up_z = 1.0 - 2.0 * (quat[0] ** 2 + quat[1] ** 2)
        goal_position, goal_yaw = self._goal_pose()
        cos, sin = np.cos, np.sin  # numpy's, as the doubled headings have always been computed
        slot_doubled = (cos(2 * self._slot_yaw), sin(2 * self._slot_yaw))
        block_doubled = (cos(2 * byaw), sin(2 * byaw))
        relative = 2 * (byaw - self._tool_yaw)
        on, held = self.scene.suction.on, self.scene.suction.held is not None
        # Filled field by field in float64, then made float32 once (as one concatenation would).
        observation = np.empty(OBS_SIZE)
        field = OBSERVATION_SLICES
        observation[field["joint_angles"]] = self._q
        observation[field["joint_velocities"]] = self._qd
        observation[field["joint_goal"]] = self.scene.arm.goal
        observation[field["tool_position"]] = self._tool_pos
        observation[field["tool_yaw_cos_sin"]] = (math.cos(self._tool_yaw), math.sin(self._tool_yaw))
        observation[field["target_tool_position"]] = goal_position
        observation[field["target_tool_yaw_cos_sin"]] = (math.cos(goal_yaw), math.sin(goal_yaw))
        observation[field["suction_on_held"]] = (float(on), float(held))
        observation[field["block_position"]] = pos
        observation[field["block_yaw_cos_sin_2"]] = block_doubled
        observation[field["block_up_z"]] = up_z
        observation[field["block_velocity"]] = self._block_velocity
        observation[field["block_minus_tool"]] = pos - self._tool_pos
        observation[field["block_yaw_in_tool_cos_sin_2"]] = (cos(relative), sin(relative))
        observation[field["slot_position"]] = self._slot_center
        observation[field["slot_yaw_cos_sin_2"]] = slot_doubled
        observation[field["slot_minus_block"]] = self._slot_center - pos
        observation[field["tower_top"]] = self._tower_top()
        achieved = np.array([*pos.tolist(), *block_doubled, float(settled)], dtype=np.float32)
        desired = np.array([*self._slot_center.tolist(), *slot_doubled, 1.0], dtype=np.float32)
        return {"observation": observation.astype(np.float32), "achieved_goal": achieved, "desired_goal": desired}

    def _tower_top(self) -> np.ndarray:
        per_layer = self.layout.blocks_per_layer
        layer = self._slot // per_layer
        out = np.zeros((_TOP_SLOTS, 4))
        first = (layer - 1) * per_layer
        for k, slot in enumerate(range(first, first + _TOP_SLOTS)):
            if slot < 0 or slot not in self._slot_block:
                continue
            out[k, 0] = 1.0
            out[k, 1:] = self._positions[self._slot_block[slot]] - self._slot_centres[slot]
        return out.ravel()


def _total(terms: dict[str, np.ndarray]) -> np.ndarray:
    """The sum of the reward's terms, always in the same order (so a step's reward and
    ``compute_reward`` agree to the last bit)."""
    return terms["reward_distance"] + terms["reward_yaw"] + terms["reward_reach"] + terms["reward_placed"]


def _int_in(value: Any, lo: int, hi: int) -> bool:
    """An int (numpy's too, not a bool) in [lo, hi]."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool) and lo <= value <= hi


def _number_in(value: Any, lo: float, hi: float) -> bool:
    """A real number (not a bool) in [lo, hi]; NaN is not."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        return False
    return lo <= value <= hi


def _config(value: Any, cls: type, name: str, accepted: str) -> Any:
    """``value`` as a ``cls`` dataclass: itself, or made from a dict of its fields (as JSON kwargs give)."""
    if isinstance(value, cls):
        return value
    if isinstance(value, dict):
        fields = sorted(f.name for f in dataclasses.fields(cls))
        unknown = sorted(set(value) - set(fields), key=str)
        if unknown:
            raise ValueError(f"{name} has no field {unknown[0]!r}; its fields are {fields}")
        return cls(**value)
    raise ValueError(f"{name} must be {accepted}, got {value!r}")


def _info_field(info, key: str, shape: tuple[int, ...]) -> np.ndarray:
    """``info[key]`` as an array of ``shape``, for one info dict or a batch of them."""
    try:
        if isinstance(info, dict):
            return np.broadcast_to(np.asarray(info[key]), shape)
        return np.asarray([i[key] for i in np.ravel(info)]).reshape(shape)
    except KeyError:
        raise KeyError(
            f"the dense reward needs info[{key!r}]; with HerReplayBuffer pass replay_buffer_kwargs "
            "copy_info_dict=True, or use reward_type='sparse'"
        ) from None
