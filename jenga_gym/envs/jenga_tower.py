"""``JengaTower-v0``: the report's arm picks blocks from a feeder and builds the Jenga tower."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from jenga_gym.kinematics import ArmSpec, UnreachableError, forward_kinematics, inverse_kinematics
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.sim.scene import FeederConfig, JengaScene
from jenga_gym.success import CRITERIA, block_yaw, goal_errors, placement_errors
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
_STEPS_PER_BLOCK = 200  # ~8.3 s at 24 Hz; the scripted expert needs about 110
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


def _doubled(yaw) -> np.ndarray:
    return np.stack([np.cos(2 * np.asarray(yaw)), np.sin(2 * np.asarray(yaw))], axis=-1)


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
    - ``"dense"``: ``-|p_block - p_goal| - 0.01 yaw_error - 0.5 reach`` plus 1 when the block
      counts; ``reach`` is the tool's distance to the block's top while the block is not held.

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
    feeder_jitter_xy      feeder position jitter half-width (m), default 0.01
    feeder_jitter_yaw     feeder yaw jitter half-width (rad), default 15 deg
    physics               ``"fast"`` (default), ``"full"``, ``"precise"`` or a PhysicsConfig
    steps_per_block       time limit per block of the episode, default 200 (8.3 s)
    start_held            curriculum: probability that an episode starts with its first block
                          already in the cup, 2-6 cm above its slot (default 0: from the feeder;
                          ``reset(options={"start_held": True})`` forces it)
    render_size           (width, height) of ``rgb_array`` frames, default (480, 480)
    ====================  ===========================================================
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 24}

    def __init__(
        self,
        action_mode: str = "cartesian",
        blocks_per_episode: int = 1,
        start_layers: int | str = "random",
        reward_type: str = "sparse",
        render_mode: str | None = None,
        feeder_jitter_xy: float = 0.01,
        feeder_jitter_yaw: float = math.radians(15.0),
        physics: str | PhysicsConfig = "fast",
        steps_per_block: int = _STEPS_PER_BLOCK,
        start_held: float = 0.0,
        render_size: tuple[int, int] = (480, 480),
        spec: ArmSpec | None = None,
        layout: TowerLayout | None = None,
    ):
        if action_mode not in ACTION_SCALES:
            raise ValueError(f"action_mode must be one of {sorted(ACTION_SCALES)}, got {action_mode!r}")
        if reward_type not in ("sparse", "dense"):
            raise ValueError(f"reward_type must be 'sparse' or 'dense', got {reward_type!r}")
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}")
        self.layout = layout or TowerLayout()
        n = self.layout.n_blocks
        if isinstance(blocks_per_episode, bool) or not (isinstance(blocks_per_episode, (int, np.integer)) and 1 <= blocks_per_episode <= n):
            raise ValueError(f"blocks_per_episode must be an int in [1, {n}], got {blocks_per_episode!r}")
        max_layers = (n - blocks_per_episode) // self.layout.blocks_per_layer
        if start_layers != "random" and (
            isinstance(start_layers, bool) or not isinstance(start_layers, (int, np.integer)) or not 0 <= start_layers <= max_layers
        ):
            raise ValueError(
                f"start_layers must be 'random' or an int in [0, {max_layers}] for blocks_per_episode="
                f"{blocks_per_episode}, got {start_layers!r}"
            )
        if isinstance(steps_per_block, bool) or not (isinstance(steps_per_block, (int, np.integer))
                                                     and 1 <= steps_per_block <= 100_000):
            raise ValueError(f"steps_per_block must be an int in [1, 100000], got {steps_per_block!r}")
        if not (len(render_size) == 2 and all(isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                                              and 16 <= v <= 4096 for v in render_size)):
            raise ValueError(f"render_size must be (width, height) with ints in [16, 4096], got {render_size!r}")
        if isinstance(start_held, bool) or not (isinstance(start_held, (int, float)) and 0.0 <= start_held <= 1.0):
            raise ValueError(f"start_held must be a probability in [0, 1], got {start_held!r}")
        self.start_held = float(start_held)
        if isinstance(physics, str):
            physics = PhysicsConfig.preset(physics)
        elif not isinstance(physics, PhysicsConfig):
            raise ValueError(f"physics must be 'fast', 'full', 'precise' or a PhysicsConfig, got {physics!r}")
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
        self.scene = JengaScene(
            self.spec_arm, self.layout, physics,
            FeederConfig(jitter_xy=feeder_jitter_xy, jitter_yaw=feeder_jitter_yaw), gui=render_mode == "human",
        )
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
        self._reset_done = False

    # -- Gymnasium API --------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        rng = self.np_random
        options = options or {}
        layers = options.get("start_layers", self.start_layers)
        if layers == "random":
            layers = int(rng.integers(0, self.max_start_layers + 1))
        elif isinstance(layers, bool) or not (isinstance(layers, (int, np.integer)) and 0 <= layers <= self.max_start_layers):
            raise ValueError(f"options['start_layers'] must be 'random' or an int in [0, {self.max_start_layers}], got {layers!r}")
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
        return self._observation(judged["block_settled"]), self._info(judged)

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
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], info))
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray | float:
        """Reward of reaching ``achieved_goal`` when ``desired_goal`` was asked, vectorised over a
        leading batch (``info`` a dict, or a sequence of dicts as HerReplayBuffer passes)."""
        achieved_goal, desired_goal = np.asarray(achieved_goal), np.asarray(desired_goal)
        xy, z, yaw = goal_errors(achieved_goal, desired_goal)
        # A goal asking for a settled block needs one; a relabelled goal of a held block does not.
        settled = (achieved_goal[..., 5] >= 0.5) | (desired_goal[..., 5] < 0.5)
        counts = self.criteria.within(xy, z, yaw) & settled
        if self.reward_type == "sparse":
            reward = counts.astype(np.float64) - 1.0
        else:
            reach = _info_field(info, "reach_distance", np.shape(xy))
            distance = np.sqrt(xy * xy + z * z)
            reward = -distance - 0.01 * yaw - 0.5 * reach + counts.astype(np.float64)
        return reward if np.ndim(reward) else float(reward)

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
        self._tool_yaw = float(block_yaw(tool_quat))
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
        moved = np.linalg.norm(self._positions[: self._block] - self._reference, axis=1)
        disturbance = float(moved.max()) if moved.size else 0.0
        slots = list(self._slot_block)
        if slots:
            tower = [self._slot_block[s] for s in slots]
            drift = float(np.linalg.norm(self._positions[tower] - self._slot_centres[slots], axis=1).max())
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
        q5 = math.remainder(math.pi / 2 + q[0] - yaw, 2 * math.pi)
        q[4] = min(max(q5, self._q_min[4]), self._q_max[4])
        return q

    def _goal_pose(self) -> tuple[np.ndarray, float]:
        """Tool position and heading at the servos' goal (forward kinematics, cached per goal)."""
        goal = self.scene.arm.goal
        cached = self._goal_cache
        if cached is None or not np.array_equal(cached[0], goal):
            T = forward_kinematics(goal, self.spec_arm)
            cached = self._goal_cache = (goal.copy(), T[:3, 3].copy(), math.atan2(T[1, 0], T[0, 0]))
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
        byaw = float(block_yaw(quat))
        up_z = 1.0 - 2.0 * (quat[0] ** 2 + quat[1] ** 2)
        goal_position, goal_yaw = self._goal_pose()
        slot_doubled = _doubled(self._slot_yaw)
        parts = [
            self._q, self._qd, self.scene.arm.goal,
            self._tool_pos, (math.cos(self._tool_yaw), math.sin(self._tool_yaw)),
            goal_position, (math.cos(goal_yaw), math.sin(goal_yaw)),
            self.scene.suction.state(),
            pos, _doubled(byaw), (up_z,), self._block_velocity,
            pos - self._tool_pos, _doubled(byaw - self._tool_yaw),
            self._slot_center, slot_doubled, self._slot_center - pos,
            self._tower_top(),
        ]
        observation = np.concatenate([np.asarray(x, dtype=np.float64).ravel() for x in parts]).astype(np.float32)
        achieved = np.concatenate([pos, _doubled(byaw), [float(settled)]]).astype(np.float32)
        desired = np.concatenate([self._slot_center, slot_doubled, [1.0]]).astype(np.float32)
        return {"observation": observation, "achieved_goal": achieved, "desired_goal": desired}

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
