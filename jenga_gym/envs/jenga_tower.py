"""``JengaTower-v0``: the report's arm picks blocks from a feeder and builds the Jenga tower.

The environment composes the parts as panda-gym's ``RobotTaskEnv`` does: the scene (``jenga_gym.sim``)
simulates, a controller (:mod:`jenga_gym.envs.controllers`) maps the action to the servos' goal, the
task (:mod:`jenga_gym.envs.placement`) judges and rewards, and the observation builder
(:mod:`jenga_gym.envs.observation`) fills the observation. This module checks the arguments, and
runs the episode: reset, step, the next block, the stand test.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from jenga_gym.envs.controllers import ACTION_SCALES, GoalPose, make_controller
from jenga_gym.envs.observation import (
    OBS_SIZE,
    OBSERVATION_LAYOUT,
    OBSERVATION_SLICES,
    ObservationBuilder,
    Readings,
    obs_field,
)
from jenga_gym.envs.placement import GOAL_SIZE, REWARD_TYPES, PlacementTask, total_reward
from jenga_gym.kinematics import ArmSpec, UnreachableError, inverse_kinematics
from jenga_gym.sim.camera import CAMERA_PRESETS, CameraConfig
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.sim.scene import FeederConfig, JengaScene, SceneState
from jenga_gym.success import CRITERIA
from jenga_gym.tower import TowerLayout
from jenga_gym.validation import is_int_in, is_number_in

__all__ = ["JengaTowerEnv", "OBSERVATION_LAYOUT", "OBSERVATION_SLICES", "ACTION_SCALES", "obs_field", "HOME_TOOL",
           "OBS_SIZE", "GOAL_SIZE", "OBS_MODES"]

HOME_TOOL = (-0.09, 0.24, 0.30)  # m: where the tool starts, above, between the feeder and the tower
START_POSES = ("home", "released")
RELEASED_CLEARANCE = 0.005  # m: the cup over the top face of the block just let go, at the "released" start
# ~8.3 s at 24 Hz; the scripted expert takes ~100 steps per block (~111 over the whole build, results/)
_STEPS_PER_BLOCK = 200
_MAX_REWARD_WEIGHT = 100.0  # the dense reward's weights are in [0, this]
OBS_MODES = ("state", "rgb", "depth", "rgbd", "state+rgbd")
IMAGE_ONLY_MODES = ("rgb", "depth", "rgbd")  # proprioception and images: no block, slot or tower field
_IMAGES = {"state": (False, False), "rgb": (True, False), "depth": (False, True), "rgbd": (True, True),
           "state+rgbd": (True, True)}  # (RGB, depth) of each obs_mode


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
    cartesian     4      suction on if > 0 (``release_steps``)      -
    joint         0-4    joint goal delta q1..q5                    0.05 rad per step
    joint         5      suction on if > 0 (``release_steps``)      -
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

    **Camera observations** (``obs_mode``). ``"state"`` (the default) is the table above. The others add
    uint8 images, channels first (the layout SB3's CNNs take, with no transposing wrapper), of every camera of
    ``cameras``: ``<name>_rgb`` ``Box(0, 255, (3, height, width))`` and ``<name>_depth``
    ``Box(0, 255, (1, height, width))``,
    depth along the optical axis, linear between the camera's clipping planes:
    ``depth_m = near + value (far - near) / 255`` (``jenga_gym.sim.camera.decode_depth``).

    ==============  ===================================================================
    obs_mode        ``observation`` and images
    ==============  ===================================================================
    ``state``       every field above; no image
    ``rgb``         proprioception only: the fields from ``joint_angles`` to
                    ``suction_on_held`` (27 values); RGB
    ``depth``       proprioception; depth
    ``rgbd``        proprioception; RGB and depth
    ``state+rgbd``  every field; RGB and depth
    ==============  ===================================================================

    The cameras: ``"scene"``, fixed, looking at the arm, the feeder and the tower (84 x 84, depth 0.3-1.3 m),
    and ``"wrist"``, on the tool beside the cup, looking along it (84 x 84, depth 0.02-0.52 m). Each is
    configurable (``jenga_gym.sim.camera.CameraConfig``); ``env.unwrapped.sensor_params()`` gives their
    intrinsics and extrinsics (OpenCV convention) at the current step. The goals stay in every mode, for HER.

    ``achieved_goal`` is the current block's ``(x, y, z, cos 2 yaw, sin 2 yaw, settled)`` with
    ``settled`` 1 when it is unheld and at rest and no other tower block moved > 5 mm;
    ``desired_goal`` is its slot's, with ``settled`` 1.

    **Rewards** (``compute_reward(achieved_goal, desired_goal, info)`` equals the step's reward,
    vectorised, so ``HerReplayBuffer`` works; without a failure penalty, the sparse reward needs
    nothing from ``info``). A block *counts* when it is within 5 mm x-y, 3 mm z and 5 deg yaw of
    the goal, and settled when the goal asks for it:

    - ``"sparse"``: 0 when the block counts, else -1.
    - ``"dense"``: ``-|p_block - p_goal| - dense_yaw_weight yaw_error - dense_reach_weight reach``
      plus 1 when the block counts (m, rad, m; the yaw error is half-turn symmetric, in
      [0, 90 deg]); ``reach`` is the tool's distance to the block's top while the block is not
      held, 0 while it is.

    On either reward, the step that ends an episode in a failure (a collapse, or the tower
    disturbed) also loses ``failure_penalty`` per control step left to the time limit. Every step
    of an unplaced block costs, so without it knocking the tower over is the quickest way out of
    the episode (PPO learns that on ``JengaPlaceDense-v0``, SAC + HER on ``JengaPlace-v0``; the
    ``v1`` ids of the ladder set it to 1, and ``compute_reward`` then needs ``info``). With
    ``end_when_released``, a drop ends the episode too, and loses the same per step left, but only
    under a goal the block misses: a goal relabelled (by HER) to where it came to rest makes that step
    a placement.

    ``info`` (of every step, and of the reset) holds the reward's terms, which add up to it:

    ===============  ==========================  =================================
    info key         sparse                      dense
    ===============  ==========================  =================================
    reward_distance  0                           ``-|p_block - p_goal|``
    reward_yaw       0                           ``-dense_yaw_weight yaw_error``
    reward_reach     0                           ``-dense_reach_weight reach``
    reward_placed    0 when it counts, else -1   1 when it counts, else 0
    reward_failure   as in the dense column      ``-failure_penalty x
                                                 (info["failure_steps_left"]
                                                 + info["drop_steps_left"] x
                                                 (0 when it counts, else 1))``
    ===============  ==========================  =================================

    ``info["failure_steps_left"]`` is the control steps left to the time limit on the step that
    ends the episode in a failure, ``info["drop_steps_left"]`` the same on the step that ends it in
    a drop (``info["dropped"]``); each is 0 on every other step.

    Besides the placement's errors and the tower's state, ``info["completes_tower"]`` says whether the
    episode's last block is the tower's 54th (its end then includes the stand test), and
    ``info["start_layers"]`` and ``info["start_blocks"]`` give the whole layers and the blocks built at reset.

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
      episode), and with ``start_partial_layer`` 0 to 2 blocks of the next layer (uniform, as many
      as leave room), each block up to 0.3 mm off its slot in x-y and 0.3 deg in yaw, settled for 0.05 s;
    - with ``start_pose="released"`` and a block built, the arm at rest with the empty cup 5 mm over
      the top face of the last built block, turned to its heading, as a build leaves it just after that
      block's release (so a single-block episode is one cycle of a build: off the tower, to the feeder,
      and back to the next slot); with none built, the home pose;
    - the episode's first block lying flat at the feeder (by default centre (-0.25, 0.25) m, long
      axis pointing at the arm's base) with uniform jitter of up to ``jitter_xy`` (10 mm) in x and
      y and ``jitter_yaw`` (15 deg) in yaw. Each later block of the episode arrives there the same
      way at the start of the step after its predecessor was placed;
    - with probability ``start_held`` (``options={"start_held": True}`` always, ``False`` never)
      the block starts in the cup instead, 2-6 cm above its slot (lower where the arm cannot reach
      that high), up to 2 cm off in x-y and 10 deg in yaw, the cup turned up to 45 deg on it, and
      the arm at that pose instead of the home pose;
    - every random draw comes from ``np_random``, seeded by ``reset(seed=...)``, in this order: the
      start layers (when random), the partial layer's blocks (with ``start_partial_layer``), the built
      blocks' offsets, the ``start_held`` draw (unless the
      option decides), then the feeder jitter or the held pose. The same seed gives the same episode.

    **Termination**: all the episode's blocks placed (and, when that completes the 54-block
    tower, the tower standing for 2 s with every block dynamic), or a collapse (a tower block
    > 20 mm from its slot), or, with ``end_when_disturbed`` N > 0, the tower disturbed (a tower
    block > 5 mm from where it stood when the current block was picked) for N steps in a row:
    the current block cannot then count as placed, and in the project's recordings no tower
    disturbed for 96 steps or more came back (``info["disturbed"]``); or, with
    ``end_when_released``, a drop: the current block, having been in the cup, out of it and settled
    where it does not count (``info["dropped"]``). The cup could pick it up again; the episode does not
    wait for that, so that each episode is one carry and one release.
    **Truncation**: after ``steps_per_block x blocks_per_episode`` steps
    (``gym.make``'s own ``max_episode_steps`` adds a TimeLimit, which can only shorten that).

    **Arguments**

    =====================  ===========================================================
    action_mode            ``"cartesian"`` (default) or ``"joint"``
    blocks_per_episode     1 (the placement skill, default) .. 54 (the whole build)
    start_layers           layers built and settled at reset: int, or ``"random"``
                           (uniform over those leaving room for the episode's blocks)
    start_partial_layer    also build 0-2 blocks of the next layer at reset (uniform over
                           those leaving room), so an episode's first slot is any of a
                           layer's; default False (always a layer's first)
    start_pose             where the arm starts: ``"home"`` (default) or ``"released"``
                           (just over the last built block, as after its release)
    reward_type            ``"sparse"`` (default) or ``"dense"``
    render_mode            ``None``, ``"rgb_array"`` or ``"human"`` (PyBullet GUI)
    feeder_jitter_xy       shorthand replacing ``feeder``'s ``jitter_xy``: position jitter
                           half-width (m) in [0, 0.03]; default None: the feeder's (0.01)
    feeder_jitter_yaw      shorthand replacing ``feeder``'s ``jitter_yaw``: yaw jitter
                           half-width (rad) in [0, 45 deg]; default None: the feeder's (15 deg)
    physics                ``"fast"`` (default), ``"full"``, ``"precise"``, a ``PhysicsConfig``
                           or a dict of its fields
    steps_per_block        time limit per block of the episode, default 200 (8.3 s)
    start_held             curriculum: probability that an episode starts with its first block
                           already in the cup, 2-6 cm above its slot (default 0: from the feeder;
                           ``reset(options={"start_held": True})`` forces it)
    render_size            (width, height) of ``rgb_array`` frames, default (480, 480)
    arm                    the arm, default ``ArmSpec()`` (``spec``: its deprecated name)
    layout                 the tower, default ``TowerLayout()``
    feeder                 the pick station, configured like ``physics``: ``None`` (default
                           ``FeederConfig()``), a ``FeederConfig`` or a dict of its fields
                           (``position``, ``yaw``, ``jitter_xy``, ``jitter_yaw``; m and rad)
    dense_yaw_weight       dense reward lost per rad of yaw error, in [0, 100], default 0.01
    dense_reach_weight     dense reward lost per m of reach, in [0, 100], default 0.5
    failure_penalty        reward lost per control step left when the episode ends in a
                           failure, in [0, 100]; default 0 (the ``v1`` ids of the ladder: 1)
    end_when_disturbed     end the episode (a failure) once the tower has stayed disturbed
                           for this many control steps; default 0: never (it runs to its
                           time limit, as before)
    end_when_released      end the episode once the current block, having been in the cup,
                           is out of it and settled without counting (a drop); default False
    release_steps          control steps the vacuum takes to vent, in [1, 50]: a held block
                           is let go once the suction command has been off this many steps
                           in a row; default 1 (at the first)
    obs_mode               ``"state"`` (default), ``"rgb"``, ``"depth"``, ``"rgbd"`` or
                           ``"state+rgbd"`` (camera observations, above)
    cameras                the cameras of an image mode: a list of preset names (``"scene"``,
                           ``"wrist"``), ``CameraConfig`` objects or dicts of their fields
                           (over the preset of their ``name``); default ``["scene"]``
    camera_renderer        ``"auto"`` (default: EGL when a GPU render node is present, else
                           PyBullet's TinyRenderer), ``"tiny"`` or ``"egl"``
    =====================  ===========================================================

    Every argument but ``arm`` and ``layout`` has a JSON form (a string, a number, a list or a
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
        start_partial_layer: bool = False,
        start_pose: str = "home",
        reward_type: str = "sparse",
        render_mode: str | None = None,
        feeder_jitter_xy: float | None = None,
        feeder_jitter_yaw: float | None = None,
        physics: str | PhysicsConfig | dict[str, Any] = "fast",
        steps_per_block: int = _STEPS_PER_BLOCK,
        start_held: float = 0.0,
        render_size: tuple[int, int] = (480, 480),
        arm: ArmSpec | None = None,
        layout: TowerLayout | None = None,
        *,
        feeder: FeederConfig | dict[str, Any] | None = None,
        dense_yaw_weight: float = 0.01,
        dense_reach_weight: float = 0.5,
        failure_penalty: float = 0.0,
        end_when_disturbed: int = 0,
        end_when_released: bool = False,
        release_steps: int = 1,
        obs_mode: str = "state",
        cameras: tuple[str | CameraConfig | dict[str, Any], ...] = ("scene",),
        camera_renderer: str = "auto",
        spec: ArmSpec | None = None,
    ):
        if spec is not None:
            if arm is not None:
                raise ValueError("give the arm as arm= only (spec= is its deprecated name)")
            warnings.warn("JengaTowerEnv(spec=...) is deprecated: pass the ArmSpec as arm=", DeprecationWarning,
                          stacklevel=2)
            arm = spec
        self.layout = layout or TowerLayout()
        checked = _checked_arguments(
            self.layout, action_mode=action_mode, blocks_per_episode=blocks_per_episode, start_layers=start_layers,
            reward_type=reward_type, render_mode=render_mode, steps_per_block=steps_per_block,
            render_size=render_size, start_held=start_held, dense_yaw_weight=dense_yaw_weight,
            dense_reach_weight=dense_reach_weight, failure_penalty=failure_penalty,
            end_when_disturbed=end_when_disturbed, end_when_released=end_when_released, release_steps=release_steps,
            obs_mode=obs_mode, start_partial_layer=start_partial_layer, start_pose=start_pose)
        self.action_mode = action_mode
        self.blocks_per_episode = int(blocks_per_episode)
        self.start_layers = start_layers
        self.max_start_layers = checked["max_start_layers"]
        self.start_partial_layer = start_partial_layer
        self.start_pose = start_pose
        self.reward_type = reward_type
        self.render_mode = render_mode
        self.render_size = tuple(int(v) for v in render_size)
        self.max_episode_steps = int(steps_per_block) * self.blocks_per_episode
        self.start_held = float(start_held)
        self.dense_yaw_weight = float(dense_yaw_weight)
        self.dense_reach_weight = float(dense_reach_weight)
        self.failure_penalty = float(failure_penalty)
        self.arm = arm or ArmSpec()
        self.criteria = CRITERIA
        # The scene refreezes the tower once every block is slower than the success definition's rest speed.
        self.release_steps = int(release_steps)
        self.scene = JengaScene(self.arm, self.layout, _physics(physics), _feeder(feeder, feeder_jitter_xy,
                                feeder_jitter_yaw), gui=render_mode == "human", rest_speed=self.criteria.rest_speed,
                                release_steps=self.release_steps)
        self.feeder = self.scene.feeder  # as the arm and the layout: what an expert built for this env reads
        self.home_q = inverse_kinematics(HOME_TOOL, None, spec=self.arm)
        self.goal_pose = GoalPose(self.arm)
        self.controller = make_controller(action_mode, self.arm, self.goal_pose)
        self.end_when_disturbed = int(end_when_disturbed)
        self.end_when_released = bool(end_when_released)
        self.task = PlacementTask(self.layout, self.criteria, self.blocks_per_episode, reward_type,
                                  self.dense_yaw_weight, self.dense_reach_weight, self.end_when_disturbed,
                                  self.failure_penalty, self.end_when_released)
        self.obs_mode = obs_mode
        self._images = dict(zip(("rgb", "depth"), _IMAGES[obs_mode], strict=True))
        self.cameras = _cameras(cameras) if obs_mode != "state" else ()
        if self.cameras:
            self.scene.attach_cameras(self.cameras, camera_renderer)
        self.observation_builder = ObservationBuilder(proprioception_only=obs_mode in IMAGE_ONLY_MODES)
        self._scale = self.controller.scale
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(self._scale) + 1,), dtype=np.float32)
        goal_box = spaces.Box(-np.inf, np.inf, shape=(GOAL_SIZE,), dtype=np.float32)
        keys = {
            "observation": spaces.Box(-np.inf, np.inf, shape=(self.observation_builder.size,), dtype=np.float32),
            "achieved_goal": goal_box,
            "desired_goal": goal_box,
        }
        for camera in self.cameras:  # uint8, channels first: SB3's CombinedExtractor gives each its CNN as is
            for kind, channels in (("rgb", 3), ("depth", 1)):
                if self._images[kind]:
                    shape = (channels, camera.height, camera.width)
                    keys[f"{camera.name}_{kind}"] = spaces.Box(0, 255, shape, np.uint8)
        self.observation_space = spaces.Dict(keys)
        self._reset_done = False
        self._terminated = False

    @property
    def spec_arm(self) -> ArmSpec:
        """The arm (the deprecated name of :attr:`arm`, kept for callers reading it)."""
        return self.arm

    @property
    def layers_at_start(self) -> int:
        """The layers built at this episode's reset."""
        return self.task.layers_at_start

    # -- Gymnasium API --------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        rng = self.np_random
        options = options or {}
        layers = options.get("start_layers", self.start_layers)
        if layers == "random":
            layers = int(rng.integers(0, self.max_start_layers + 1))
        elif not is_int_in(layers, 0, self.max_start_layers):
            raise ValueError(
                f"options['start_layers'] must be 'random' or an int in [0, {self.max_start_layers}], got {layers!r}")
        partial = 0
        if self.start_partial_layer:
            room = self.layout.n_blocks - self.blocks_per_episode - layers * self.layout.blocks_per_layer
            partial = int(rng.integers(0, min(self.layout.blocks_per_layer - 1, room) + 1))
        built = self.task.reset(layers, partial)
        start_q = self._released_q(built - 1) if self.start_pose == "released" and built else self.home_q
        self.scene.reset(rng, built, start_q)
        self._steps = 0
        self._next_block_pending = False
        held = options.get("start_held", None)
        held = bool(rng.random() < self.start_held) if held is None else bool(held)
        self._start_block(rng, held=held)
        self._reset_done = True
        self._terminated = False
        judged = self._read_and_judge()
        obs = self._observation(judged["block_settled"])
        info = self._info(judged)
        self._add_reward_terms(obs, info)  # the reset's info has the step's keys
        return obs, info

    def step(self, action):
        if not self._reset_done:
            raise RuntimeError("call reset() before step()")
        if self._terminated:
            # A step past the end would judge the last block again (and count it twice).
            raise RuntimeError(f"the episode terminated at step {self._steps}: call reset() before step()")
        action = np.asarray(action, dtype=np.float64)
        if action.shape != self.action_space.shape:
            raise ValueError(f"action must have shape {self.action_space.shape}, got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action must be finite (no NaN or inf), got {action.tolist()}")
        action = np.clip(action, -1.0, 1.0)
        if self._next_block_pending:
            self._next_block_pending = False
            self._start_block(self.np_random)
        q_goal = self.controller.joint_goal(action[:-1] * self._scale, self._state)
        self.scene.step(q_goal, bool(action[-1] > 0.0))
        self._steps += 1
        judged = self._read_and_judge()
        terminated, failure_steps_left, drop_steps_left = False, 0, 0
        if judged["collapsed"] or judged["disturbed"]:
            terminated, failure_steps_left = True, self.max_episode_steps - self._steps
        elif judged["dropped"]:
            terminated, drop_steps_left = True, self.max_episode_steps - self._steps
        elif judged["placed"]:
            self.scene.add_to_tower(self.task.block)
            if not self.task.count_placement(judged["errors"]):
                # This step still reports the placed block (its reward is the placement's); the
                # feeder presents the next one at the start of the next step.
                self._next_block_pending = True
            else:
                terminated = True
                if self.task.completes_tower:
                    self.task.tower_stood = self._stand_test()
        truncated = not terminated and self._steps >= self.max_episode_steps
        self._terminated = terminated
        obs = self._observation(judged["block_settled"])
        info = self._info(judged, failure_steps_left, drop_steps_left)
        reward = self._add_reward_terms(obs, info)
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray | float:
        """Reward of reaching ``achieved_goal`` when ``desired_goal`` was asked, vectorised over a
        leading batch (``info`` a dict, or a sequence of dicts as HerReplayBuffer passes)."""
        reward = total_reward(self.task.reward_terms(achieved_goal, desired_goal, info))
        return reward if np.ndim(reward) else float(reward)

    def _add_reward_terms(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> float:
        """Put the reward's terms for ``obs`` into ``info``. :return: the reward, as ``compute_reward`` has it"""
        terms = self.task.reward_terms(obs["achieved_goal"], obs["desired_goal"], info)
        info.update({key: float(value) for key, value in terms.items()})
        return float(total_reward(terms))

    def render(self):
        if self.render_mode == "rgb_array":
            return self.scene.render(*self.render_size)
        return None

    def close(self) -> None:
        self.scene.close()

    # -- episode logic --------------------------------------------------------------------
    def _start_block(self, rng: np.random.Generator, held: bool = False) -> None:
        """The feeder presents the block for the next slot of the episode (or, for the
        ``start_held`` curriculum, the episode starts with it in the cup above its slot)."""
        self.task.next_slot()
        block = self._block_in_cup(rng) if held else self.scene.present_block(rng)
        positions, _ = self.scene.block_poses()
        self.task.begin_block(block, positions)

    def _released_q(self, slot: int) -> np.ndarray:
        """The arm's joints with the empty cup just over the top face of the block in ``slot``, turned to its
        heading: where a build leaves the arm as it lets go of that block."""
        top, yaw = self.layout.slot_pose(*self.layout.slot_of(slot))
        return inverse_kinematics(tuple(top + np.array([0.0, 0.0, RELEASED_CLEARANCE])), yaw, spec=self.arm)

    def _block_in_cup(self, rng: np.random.Generator) -> int:
        """A held block 2-6 cm above its slot (less where the arm cannot reach so high), up to 2 cm
        off in x-y and 10 deg in yaw."""
        task = self.task
        top = task.slot_center + np.array([0.0, 0.0, self.layout.block.height])
        tool = top + np.concatenate([rng.uniform(-0.02, 0.02, 2), [rng.uniform(0.02, 0.06)]])
        block_yaw = task.slot_yaw + rng.uniform(-1.0, 1.0) * math.radians(10)
        grasp = rng.uniform(-1.0, 1.0) * math.pi / 4  # the tool's heading relative to the block
        while True:  # over the top layers the arm cannot reach 6 cm up: come down until it can
            try:
                q = inverse_kinematics(tuple(tool), block_yaw + grasp, spec=self.arm)  # q5 folded
                break
            except UnreachableError:
                if tool[2] <= top[2] + 0.01:
                    raise
                tool[2] -= 0.005
        return self.scene.present_block_in_cup(q, block_yaw)

    def _read_and_judge(self) -> dict[str, Any]:
        """Read the scene after the step and judge the placement and the tower."""
        self._state: SceneState = self.scene.read(self.task.block)
        self.task.observe(self._state)
        return self.task.judge(self._state)

    def _stand_test(self) -> bool:
        """The finished tower stands for ``stand_time`` s with every block dynamic."""
        before, _ = self.scene.block_poses()
        self.scene.stand(self.criteria.stand_time)
        after, quats = self.scene.block_poses()
        self._state.block_positions, self._state.block_quaternions = after, quats
        return self.task.tower_stands(before, after)

    def _info(self, judged: dict[str, Any], failure_steps_left: int = 0, drop_steps_left: int = 0) -> dict[str, Any]:
        info = self.task.info(judged, self._state)
        info["sim_time"] = self.scene.sim_time
        info["failure_steps_left"] = failure_steps_left
        info["drop_steps_left"] = drop_steps_left
        return info

    def _observation(self, settled: bool) -> dict[str, np.ndarray]:
        state = self._state
        goal_position, goal_yaw = self.goal_pose(state.joint_goal)
        readings = Readings(state, self.task, goal_position, goal_yaw)
        obs = {"observation": self.observation_builder.build(readings),
               "achieved_goal": self.task.achieved_goal(state, settled),
               "desired_goal": self.task.desired_goal()}
        if self.cameras:
            obs.update(self.scene.camera_images(state, **self._images))
        return obs

    def sensor_params(self) -> dict[str, dict[str, np.ndarray]]:
        """Each camera's intrinsics and extrinsics now (the wrist camera's move with the tool), as
        :meth:`jenga_gym.sim.camera.CameraRig.params` gives them; empty with ``obs_mode="state"``."""
        if not self.cameras:
            return {}
        if not self._reset_done:
            raise RuntimeError("sensor_params() needs reset() first: the wrist camera's pose comes from the arm's")
        return self.scene.cameras.params(self._state.tool_position, self._state.tool_quaternion)


def _checked_arguments(layout: TowerLayout, **kw: Any) -> dict[str, Any]:
    """Raise ``ValueError`` for an argument of the environment out of its range.

    :return: what the checks work out on the way: ``max_start_layers``
    """
    if kw["action_mode"] not in ACTION_SCALES:
        raise ValueError(f"action_mode must be one of {sorted(ACTION_SCALES)}, got {kw['action_mode']!r}")
    if kw["reward_type"] not in REWARD_TYPES:
        raise ValueError(f"reward_type must be 'sparse' or 'dense', got {kw['reward_type']!r}")
    if kw["render_mode"] not in (None, *JengaTowerEnv.metadata["render_modes"]):
        raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {kw['render_mode']!r}")
    n, blocks, start_layers = layout.n_blocks, kw["blocks_per_episode"], kw["start_layers"]
    if not is_int_in(blocks, 1, n):
        raise ValueError(f"blocks_per_episode must be an int in [1, {n}], got {blocks!r}")
    max_layers = (n - blocks) // layout.blocks_per_layer
    if start_layers != "random" and not is_int_in(start_layers, 0, max_layers):
        raise ValueError(
            f"start_layers must be 'random' or an int in [0, {max_layers}] for blocks_per_episode="
            f"{blocks}, got {start_layers!r}"
        )
    if not is_int_in(kw["steps_per_block"], 1, 100_000):
        raise ValueError(f"steps_per_block must be an int in [1, 100000], got {kw['steps_per_block']!r}")
    if not is_int_in(kw["end_when_disturbed"], 0, 100_000):
        raise ValueError(f"end_when_disturbed must be an int in [0, 100000] (control steps; 0: never), got "
                         f"{kw['end_when_disturbed']!r}")
    if not isinstance(kw["end_when_released"], bool):
        raise ValueError(f"end_when_released must be True or False, got {kw['end_when_released']!r}")
    if not is_int_in(kw["release_steps"], 1, 50):
        raise ValueError(f"release_steps must be an int in [1, 50] (control steps), got {kw['release_steps']!r}")
    size = kw["render_size"]
    if not (len(size) == 2 and all(is_int_in(v, 16, 4096) for v in size)):
        raise ValueError(f"render_size must be (width, height) with ints in [16, 4096], got {size!r}")
    if not isinstance(kw["start_partial_layer"], bool):
        raise ValueError(f"start_partial_layer must be True or False, got {kw['start_partial_layer']!r}")
    if kw["start_pose"] not in START_POSES:
        raise ValueError(f"start_pose must be one of {list(START_POSES)}, got {kw['start_pose']!r}")
    if not is_number_in(kw["start_held"], 0.0, 1.0):
        raise ValueError(f"start_held must be a probability in [0, 1], got {kw['start_held']!r}")
    if kw["obs_mode"] not in OBS_MODES:
        raise ValueError(f"obs_mode must be one of {list(OBS_MODES)}, got {kw['obs_mode']!r}")
    for name in ("dense_yaw_weight", "dense_reach_weight", "failure_penalty"):
        if not is_number_in(kw[name], 0.0, _MAX_REWARD_WEIGHT):
            raise ValueError(f"{name} must be a number in [0, {_MAX_REWARD_WEIGHT:g}], got {kw[name]!r}")
    return {"max_start_layers": max_layers}


def _physics(value: Any) -> PhysicsConfig:
    """The ``physics`` argument as a ``PhysicsConfig``."""
    if isinstance(value, str):
        return PhysicsConfig.preset(value)
    return _config(value, PhysicsConfig, "physics",
                   "'fast', 'full', 'precise' or a PhysicsConfig (or a dict of its fields)")


def _feeder(value: Any, jitter_xy: float | None, jitter_yaw: float | None) -> FeederConfig:
    """The ``feeder`` argument as a ``FeederConfig``, with the jitter shorthands put in."""
    feeder = FeederConfig() if value is None else _config(
        value, FeederConfig, "feeder", "None, a FeederConfig or a dict of its fields")
    jitter = {"jitter_xy": jitter_xy, "jitter_yaw": jitter_yaw}
    return dataclasses.replace(feeder, **{k: v for k, v in jitter.items() if v is not None})


def _cameras(value: Any) -> tuple[CameraConfig, ...]:
    """The ``cameras`` argument as CameraConfigs: each a preset's name (``"scene"``, ``"wrist"``), a CameraConfig,
    or a dict of its fields (over the preset of its ``name``, if there is one)."""
    if isinstance(value, str | CameraConfig | dict):
        value = (value,)
    if not isinstance(value, list | tuple) or not value:
        raise ValueError(f"cameras must be a non-empty list of camera names {sorted(CAMERA_PRESETS)}, CameraConfigs "
                         f"or dicts of their fields, got {value!r}")
    out = []
    for camera in value:
        if isinstance(camera, str):
            if camera not in CAMERA_PRESETS:
                raise ValueError(f"unknown camera {camera!r}; the presets are {sorted(CAMERA_PRESETS)}")
            camera = CAMERA_PRESETS[camera]
        elif isinstance(camera, dict):
            base = CAMERA_PRESETS.get(camera.get("name"), CameraConfig(name=camera.get("name", "scene")))
            camera = _config({**dataclasses.asdict(base), **camera}, CameraConfig, "a camera",
                             "a CameraConfig or a dict of its fields")
        elif not isinstance(camera, CameraConfig):
            raise ValueError(f"a camera must be a name {sorted(CAMERA_PRESETS)}, a CameraConfig or a dict of its "
                             f"fields, got {camera!r}")
        out.append(camera)
    return tuple(out)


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
