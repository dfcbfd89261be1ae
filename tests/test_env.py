"""Tests of the Gymnasium environment ``JengaTower-v0`` (jenga_gym/envs/jenga_tower.py)."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest

import jenga_gym
from agents.rollout import run_episode
from agents.scripted import ScriptedExpert
from jenga_gym import ENV_ID
from jenga_gym.envs.jenga_tower import JengaTowerEnv, obs_field
from jenga_gym.kinematics import ArmSpec
from jenga_gym.sim import FeederConfig
from jenga_gym.success import CRITERIA
from jenga_gym.tower import TowerLayout

MODES = ("cartesian", "joint")
GOAL = 6  # (x, y, z, cos 2 yaw, sin 2 yaw, settled)
LAYOUT = TowerLayout()
SPEC = ArmSpec()
INFO_KEYS = {
    "is_success", "blocks_placed", "blocks_to_place", "slot", "placement_errors", "block_xy_error",
    "block_z_error", "block_yaw_error", "block_settled", "block_held", "reach_distance", "disturbance",
    "tower_drift", "collapsed", "tower_stood", "completes_tower", "start_layers", "start_blocks", "sim_time",
    "reward_distance", "reward_yaw", "reward_reach", "reward_placed", "reward_failure", "failure_steps_left",
}
REWARD_TERMS = ("reward_distance", "reward_yaw", "reward_reach", "reward_placed", "reward_failure")


# --------------------------------------------------------------------------- helpers


def make(**kwargs) -> JengaTowerEnv:
    return gym.make(ENV_ID, **kwargs)


def zero_action(env) -> np.ndarray:
    a = np.zeros(env.action_space.shape, dtype=np.float32)
    a[-1] = -1.0  # vacuum off
    return a


def run_subprocess(code: str, env_update: dict | None = None,
                   unset: tuple[str, ...] = ()) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env.update(env_update or {})
    for key in unset:
        env.pop(key, None)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env,
                          cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def expert_episode(env, seed: int, start_layers: int | None = None, max_steps: int = 400):
    """Run the scripted expert; :return: list of (obs, reward, terminated, truncated, info) and the reset pair."""
    expert = ScriptedExpert(env.unwrapped.action_mode)
    options = None if start_layers is None else {"start_layers": start_layers}
    obs, info = env.reset(seed=seed, options=options)
    first = (obs, info)
    trace = []
    for _ in range(max_steps):
        action, _ = expert.predict(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        trace.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return first, trace


def assert_obs_equal(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def assert_info_equal(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == b[key], key


# --------------------------------------------------------------------------- registration


def test_import_registers_the_env():
    assert ENV_ID == "JengaTower-v0"
    assert ENV_ID in gym.registry
    assert gym.registry[ENV_ID].entry_point == "jenga_gym.envs.jenga_tower:JengaTowerEnv"
    jenga_gym.register_envs()  # idempotent
    assert ENV_ID in gym.registry


def test_make_with_module_prefix_in_a_fresh_process():
    code = (
        "import sys, gymnasium\n"
        "assert 'jenga_gym' not in sys.modules\n"
        "env = gymnasium.make('jenga_gym:JengaTower-v0')\n"
        "obs, info = env.reset(seed=0)\n"
        "print(obs['observation'].shape, obs['achieved_goal'].shape, env.action_space.shape)\n"
        "env.close()\n"
    )
    result = run_subprocess(code)
    assert result.returncode == 0, result.stderr
    assert "(73,) (6,) (5,)" in result.stdout  # observation, achieved_goal, action


def test_import_does_not_import_pybullet():
    code = (
        "import sys\n"
        "import jenga_gym, gymnasium\n"
        "assert 'JengaTower-v0' in gymnasium.registry\n"
        "print('pybullet' in sys.modules, 'jenga_gym.sim.world' in sys.modules)\n"
    )
    result = run_subprocess(code)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == "False False"


# --------------------------------------------------------------------------- spaces


@pytest.mark.parametrize("mode, n_actions", [("cartesian", 5), ("joint", 6)])
def test_spaces(mode, n_actions):
    env = make(action_mode=mode)
    try:
        obs_space = env.observation_space
        assert isinstance(obs_space, gym.spaces.Dict)
        assert set(obs_space.spaces) == {"observation", "achieved_goal", "desired_goal"}
        for key, shape in (("observation", (73,)), ("achieved_goal", (GOAL,)), ("desired_goal", (GOAL,))):
            assert obs_space[key].shape == shape
            assert obs_space[key].dtype == np.float32
        act = env.action_space
        assert isinstance(act, gym.spaces.Box)
        assert act.shape == (n_actions,)
        assert act.dtype == np.float32
        np.testing.assert_array_equal(act.low, -1.0)
        np.testing.assert_array_equal(act.high, 1.0)
        obs, _ = env.reset(seed=3)
        assert obs_space.contains(obs)
        assert all(obs[k].dtype == np.float32 for k in obs)
        env.action_space.seed(3)
        for _ in range(10):
            obs, *_ = env.step(env.action_space.sample())
            assert obs_space.contains(obs)
            assert np.all(np.isfinite(obs["observation"]))
    finally:
        env.close()


def test_observation_fields_are_consistent():
    env = make(start_layers=5)
    try:
        obs, info = env.reset(seed=0)
        o = obs["observation"]
        np.testing.assert_allclose(obs_field(o, "block_position"), obs["achieved_goal"][:3])
        np.testing.assert_allclose(obs_field(o, "slot_position"), obs["desired_goal"][:3])
        np.testing.assert_allclose(obs_field(o, "slot_minus_block"), obs["desired_goal"][:3] - obs["achieved_goal"][:3],
                                   atol=1e-6)
        np.testing.assert_allclose(obs_field(o, "block_minus_tool"),
                                   obs_field(o, "block_position") - obs_field(o, "tool_position"), atol=1e-6)
        # The slot of the first block after 5 layers: layer 5, index 0; its centre 7.5 mm under the top face.
        centre, yaw = LAYOUT.block_center(5, 0)
        np.testing.assert_allclose(obs["desired_goal"][:3], centre, atol=1e-6)
        np.testing.assert_allclose(obs["desired_goal"][2], 0.015 * 5 + 0.0075, atol=1e-6)
        np.testing.assert_allclose(obs["desired_goal"][3:5], [math.cos(2 * yaw), math.sin(2 * yaw)], atol=1e-6)
        # The goal asks for a settled block; the block just presented has not rested long enough yet.
        assert obs["desired_goal"][5] == 1.0
        assert obs["achieved_goal"][5] == float(info["block_settled"]) == 0.0
        # The block lies flat on the feeder, vacuum off, nothing held.
        assert obs_field(o, "block_up_z")[0] == pytest.approx(1.0, abs=1e-3)
        assert obs_field(o, "block_position")[2] == pytest.approx(0.0075, abs=5e-4)
        np.testing.assert_array_equal(obs_field(o, "suction_on_held"), [0.0, 0.0])
        # tower_top: the target layer is empty, the layer below is full and within a millimetre.
        top = obs_field(o, "tower_top").reshape(6, 4)
        np.testing.assert_array_equal(top[:3, 0], 1.0)
        np.testing.assert_array_equal(top[3:, 0], 0.0)
        assert np.abs(top[:3, 1:]).max() < 1e-3
        assert np.linalg.norm(obs_field(o, "joint_velocities")) < 0.05
        # The vacuum switched on 0.3 m above the table: on, nothing held.
        obs, _, _, _, info = env.step(np.r_[np.zeros(4), 1.0])
        np.testing.assert_array_equal(obs_field(obs["observation"], "suction_on_held"), [1.0, 0.0])
        assert not info["block_held"]
    finally:
        env.close()


# --------------------------------------------------------------------------- checkers


@pytest.mark.parametrize("mode", MODES)
def test_gymnasium_check_env(mode):
    from gymnasium.utils.env_checker import check_env

    env = make(action_mode=mode)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # any other complaint of the checker fails the test
            warnings.filterwarnings("ignore", message=".*infinity.*")  # unbounded Box observations are by design
            check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()


@pytest.mark.parametrize("mode", MODES)
def test_sb3_check_env(mode):
    from stable_baselines3.common.env_checker import check_env

    env = JengaTowerEnv(action_mode=mode)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env, warn=True)
        assert not [str(w.message) for w in caught if "stable_baselines3" in w.filename]
    finally:
        env.close()


# --------------------------------------------------------------------------- seeding


def rollout(mode: str, seed: int, actions: np.ndarray):
    env = make(action_mode=mode, reward_type="dense")
    try:
        obs, info = env.reset(seed=seed)
        out = [(obs, 0.0, False, False, info)]
        for a in actions:
            out.append(env.step(a))
        return out
    finally:
        env.close()


@pytest.mark.parametrize("mode", MODES)
def test_same_seed_same_trajectory(mode):
    rng = np.random.default_rng(11)
    n = 6 if mode == "joint" else 5
    actions = rng.uniform(-1, 1, size=(30, n)).astype(np.float32)
    actions[10:20, -1] = 1.0  # vacuum on for a while
    a = rollout(mode, 123, actions)
    b = rollout(mode, 123, actions)  # a second environment (another PyBullet client)
    for (oa, ra, ta, tra, ia), (ob, rb, tb, trb, ib) in zip(a, b, strict=True):
        assert_obs_equal(oa, ob)
        assert ra == rb and ta == tb and tra == trb
        assert_info_equal(ia, ib)
    # The trajectory really moved the arm.
    q0 = obs_field(a[0][0]["observation"], "joint_angles")
    q1 = obs_field(a[-1][0]["observation"], "joint_angles")
    assert np.abs(q1 - q0).max() > 0.05


def test_reset_with_same_seed_in_one_env_repeats():
    env = make()
    try:
        obs_a, info_a = env.reset(seed=5)
        for _ in range(5):
            env.step(env.action_space.sample())
        obs_b, info_b = env.reset(seed=5)
        assert_obs_equal(obs_a, obs_b)
        assert_info_equal(info_a, info_b)
    finally:
        env.close()


def test_different_seeds_move_the_feeder_block():
    env = make(start_layers=0)
    try:
        goals = [env.reset(seed=s)[0]["achieved_goal"] for s in range(6)]
    finally:
        env.close()
    goals = np.array(goals)
    feeder = np.array([-0.25, 0.25])
    for g in goals:  # within the default jitter of 10 mm around the feeder, lying flat
        assert np.abs(g[:2] - feeder).max() <= 0.01 + 1e-4
        assert g[2] == pytest.approx(0.0075, abs=5e-4)
    for i in range(len(goals)):
        for j in range(i + 1, len(goals)):
            assert np.abs(goals[i] - goals[j]).max() > 1e-4, (i, j)


def test_zero_jitter_feeder_is_fixed():
    env = make(start_layers=0, feeder_jitter_xy=0.0, feeder_jitter_yaw=0.0)
    try:
        goals = np.array([env.reset(seed=s)[0]["achieved_goal"] for s in range(3)])
    finally:
        env.close()
    np.testing.assert_allclose(goals[:, :2], [[-0.25, 0.25]] * 3, atol=2e-4)
    yaw = math.atan2(0.25, -0.25)
    np.testing.assert_allclose(goals[:, 3:5], [[math.cos(2 * yaw), math.sin(2 * yaw)]] * 3, atol=1e-3)


def test_random_start_layers_spread():
    env = make(start_layers="random")
    try:
        layers = []
        for s in range(24):
            obs, info = env.reset(seed=s)
            layers.append(info["start_layers"])
            assert info["slot"] == 3 * info["start_layers"]
            assert obs["desired_goal"][2] == pytest.approx(0.015 * info["start_layers"] + 0.0075, abs=1e-6)
    finally:
        env.close()
    assert all(0 <= k <= 17 for k in layers)
    assert len(set(layers)) >= 8, layers
    assert min(layers) <= 4 and max(layers) >= 13, layers


def test_random_start_layers_leave_room_for_the_episode():
    env = make(start_layers="random", blocks_per_episode=30)  # at most (54 - 30) // 3 = 8 layers
    try:
        layers = {env.reset(seed=s)[1]["start_layers"] for s in range(12)}
    finally:
        env.close()
    assert max(layers) <= 8 and len(layers) >= 3


@pytest.mark.parametrize("layers", [0, 7, 17])
def test_start_layers_int_honoured(layers):
    env = make(start_layers=layers)
    try:
        obs, info = env.reset(seed=0)
        assert info["start_layers"] == layers
        assert info["slot"] == 3 * layers
        assert len(env.unwrapped.scene.blocks) == 3 * layers + 1  # the tower and the feeder block
        assert obs["desired_goal"][2] == pytest.approx(0.015 * layers + 0.0075, abs=1e-6)
        assert info["tower_drift"] < 0.002
    finally:
        env.close()


def test_start_layers_reset_option():
    env = make(start_layers=2)
    try:
        assert env.reset(seed=0, options={"start_layers": 9})[1]["start_layers"] == 9
        assert env.reset(seed=0)[1]["start_layers"] == 2  # the option is for one reset only
        with pytest.raises(ValueError, match="start_layers"):
            env.reset(seed=0, options={"start_layers": 18})
        with pytest.raises(ValueError, match="start_layers"):
            env.reset(seed=0, options={"start_layers": -1})
    finally:
        env.close()


def test_bool_start_layers_option_rejected():
    env = JengaTowerEnv()
    try:
        with pytest.raises(ValueError, match="start_layers"):
            env.reset(seed=0, options={"start_layers": True})
    finally:
        env.close()


def test_bool_steps_per_block_rejected():
    with pytest.raises(ValueError, match="steps_per_block"):
        JengaTowerEnv(steps_per_block=True).close()


# --------------------------------------------------------------------------- bad arguments


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"action_mode": "polar"}, r"action_mode must be one of \['cartesian', 'joint'\]"),
        ({"reward_type": "shaped"}, r"reward_type must be 'sparse' or 'dense'"),
        ({"render_mode": "rgb"}, r"render_mode must be None, 'rgb_array' or 'human'"),
        ({"blocks_per_episode": 0}, r"blocks_per_episode must be an int in \[1, 54\]"),
        ({"blocks_per_episode": 55}, r"blocks_per_episode must be an int in \[1, 54\]"),
        ({"blocks_per_episode": 1.5}, r"blocks_per_episode must be an int in \[1, 54\]"),
        ({"blocks_per_episode": True}, r"blocks_per_episode must be an int in \[1, 54\]"),
        ({"start_layers": 18}, r"start_layers must be 'random' or an int in \[0, 17\]"),
        ({"start_layers": -1}, r"start_layers must be 'random' or an int in \[0, 17\]"),
        ({"start_layers": "x"}, r"start_layers must be 'random' or an int in \[0, 17\]"),
        ({"start_layers": 2.0}, r"start_layers must be 'random' or an int"),
        ({"start_layers": True}, r"start_layers must be 'random' or an int"),
        ({"start_layers": 17, "blocks_per_episode": 4}, r"start_layers must be 'random' or an int in \[0, 16\]"),
        ({"physics": "slow"}, r"physics preset must be one of \['fast', 'full', 'precise'\]"),
        ({"physics": 3}, r"physics must be 'fast', 'full', 'precise' or a PhysicsConfig"),
        ({"feeder_jitter_xy": 0.05}, r"jitter_xy must be in \[0, 0.03\]"),
        ({"feeder_jitter_xy": -0.001}, r"jitter_xy must be in \[0, 0.03\]"),
        ({"feeder_jitter_xy": float("nan")}, r"jitter_xy must be in \[0, 0.03\]"),
        ({"feeder_jitter_yaw": 1.0}, r"jitter_yaw must be in \[0, 45\] deg"),
        ({"feeder_jitter_yaw": -0.1}, r"jitter_yaw must be in \[0, 45\] deg"),
        ({"steps_per_block": 0}, r"steps_per_block must be an int in \[1, 100000\]"),
        ({"steps_per_block": -3}, r"steps_per_block must be an int in \[1, 100000\]"),
        ({"steps_per_block": 2.5}, r"steps_per_block must be an int in \[1, 100000\]"),
        ({"steps_per_block": "10"}, r"steps_per_block must be an int in \[1, 100000\]"),
        ({"dense_yaw_weight": -0.01}, r"dense_yaw_weight must be a number in \[0, 100\]"),
        ({"dense_yaw_weight": True}, r"dense_yaw_weight must be a number in \[0, 100\]"),
        ({"dense_yaw_weight": "0.1"}, r"dense_yaw_weight must be a number in \[0, 100\]"),
        ({"failure_penalty": float("nan")}, r"failure_penalty must be a number in \[0, 100\]"),
        ({"dense_reach_weight": float("nan")}, r"dense_reach_weight must be a number in \[0, 100\]"),
        ({"dense_reach_weight": 101}, r"dense_reach_weight must be a number in \[0, 100\]"),
        ({"feeder": "left"}, r"feeder must be None, a FeederConfig or a dict of its fields"),
        ({"feeder": {"jitter": 0.0}}, r"feeder has no field 'jitter'; its fields are \['jitter_xy'"),
        ({"feeder": {"jitter_xy": 0.05}}, r"jitter_xy must be in \[0, 0.03\]"),
        ({"physics": {"time_step": 0.01}}, r"time_step must be in"),
        ({"physics": {"time_step": "fast"}}, r"time_step must be in \[1e-4, 1/240\] s, got 'fast'"),
        ({"physics": {"gravity": None}}, r"gravity must be in \[0, 20\] m/s\^2, got None"),
    ],
)
def test_bad_arguments_raise(kwargs, pattern):
    # The class directly: gym.make keeps max_episode_steps for its own TimeLimit wrapper.
    with pytest.raises(ValueError, match=pattern):
        JengaTowerEnv(**kwargs)


def test_bad_arguments_through_make():
    with pytest.raises(ValueError, match="action_mode"):
        make(action_mode="polar")
    with pytest.raises(ValueError, match="blocks_per_episode"):
        make(blocks_per_episode=55)


def test_good_edge_arguments_accepted():
    for kwargs in ({"start_layers": 16, "blocks_per_episode": 4}, {"blocks_per_episode": 54, "start_layers": 0},
                   {"blocks_per_episode": np.int64(2)},
                   {"feeder_jitter_xy": 0.03, "feeder_jitter_yaw": math.radians(45)},
                   {"physics": "precise"}, {"steps_per_block": 1},
                   {"dense_yaw_weight": 0, "dense_reach_weight": 100.0}):
        JengaTowerEnv(**kwargs).close()


@pytest.mark.parametrize("size", [(-5, 10), (0, 0), (64,)])
def test_bad_render_size_raises(size):
    # Only the constructor is called here: calling render() with (-5, 10) kills the interpreter.
    with pytest.raises(ValueError, match="render_size"):
        JengaTowerEnv(render_mode="rgb_array", render_size=size).close()


# --------------------------------------------------------------------------- actions


def test_step_before_reset_raises():
    env = JengaTowerEnv()
    try:
        with pytest.raises(RuntimeError, match="reset"):
            env.step(zero_action(env))
    finally:
        env.close()
    wrapped = make()
    try:
        with pytest.raises(Exception, match="reset"):
            wrapped.step(zero_action(wrapped))
    finally:
        wrapped.close()


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action_raises(bad):
    env = JengaTowerEnv()
    try:
        env.reset(seed=0)
        action = zero_action(env)
        action[1] = bad
        with pytest.raises(ValueError, match="finite|NaN"):
            env.step(action)
        # Still usable afterwards.
        env.step(zero_action(env))
    finally:
        env.close()


def test_step_after_termination_raises():
    # A step past the end used to judge the placed block again, count it twice and fail deep inside.
    env = JengaTowerEnv(start_layers=0)
    expert = ScriptedExpert.for_env(env)
    try:
        obs, _ = env.reset(seed=4)
        steps, terminated, truncated = 0, False, False
        while not (terminated or truncated):
            obs, _, terminated, truncated, info = env.step(expert.predict(obs)[0])
            steps += 1
        assert terminated and info["is_success"]
        with pytest.raises(RuntimeError, match=f"the episode terminated at step {steps}: call reset"):
            env.step(zero_action(env))
        env.reset(seed=4)
        env.step(zero_action(env))
    finally:
        env.close()


@pytest.mark.parametrize("mode, shape",
                         [("cartesian", (4,)), ("cartesian", (6,)), ("cartesian", (1, 5)), ("joint", (5,))])
def test_wrong_action_shape_raises(mode, shape):
    env = JengaTowerEnv(action_mode=mode)
    try:
        env.reset(seed=0)
        with pytest.raises(ValueError, match="shape"):
            env.step(np.zeros(shape, dtype=np.float32))
    finally:
        env.close()


@pytest.mark.parametrize("mode", MODES)
def test_out_of_range_action_is_clipped(mode):
    def run(scale):
        env = JengaTowerEnv(action_mode=mode)
        try:
            env.reset(seed=4)
            out = []
            for k in range(8):
                a = np.ones(env.action_space.shape, dtype=np.float64) * scale
                a[::2] *= -1
                a[-1] = scale if k > 4 else -scale
                out.append(env.step(a))
            return out
        finally:
            env.close()

    clipped, unit = run(5.0), run(1.0)
    for (oa, ra, *_), (ob, rb, *_) in zip(clipped, unit, strict=True):
        assert_obs_equal(oa, ob)
        assert ra == rb
    assert not np.allclose(obs_field(unit[-1][0]["observation"], "joint_goal"),
                           obs_field(run(0.3)[-1][0]["observation"], "joint_goal"))


def test_list_action_accepted():
    env = JengaTowerEnv()
    try:
        env.reset(seed=0)
        obs, *_ = env.step([0.0, 0.0, 0.0, 0.0, -1.0])
        assert env.observation_space.contains(obs)
    finally:
        env.close()


# --------------------------------------------------------------------------- rewards (HER identity)


@pytest.mark.parametrize("reward_type", ["sparse", "dense"])
def test_compute_reward_equals_step_reward(reward_type):
    env = make(reward_type=reward_type, start_layers=4)
    base = env.unwrapped
    try:
        records = []  # (achieved, desired, info, reward)
        env.reset(seed=1)
        env.action_space.seed(1)
        for _ in range(25):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            records.append((obs["achieved_goal"], obs["desired_goal"], info, reward))
        _, trace = expert_episode(env, seed=2)
        records += [(o["achieved_goal"], o["desired_goal"], i, r) for o, r, _, _, i in trace]
        assert trace[-1][4]["is_success"] and trace[-1][2]  # the expert succeeded: a counted block is included

        for achieved, desired, info, reward in records:
            assert isinstance(reward, float)
            assert base.compute_reward(achieved, desired, info) == reward
            assert achieved[5] == float(info["block_settled"]) and desired[5] == 1.0
            # The info's terms add up to the reward.
            terms = [info[k] for k in REWARD_TERMS]
            assert terms[0] + terms[1] + terms[2] + terms[3] == reward
            if reward_type == "sparse":
                assert reward in (0.0, -1.0)
                assert (reward == 0.0) == info["is_success"]
                assert terms[:3] == [0.0, 0.0, 0.0] and info["reward_placed"] == reward
            else:
                assert info["reward_reach"] == pytest.approx(-0.5 * info["reach_distance"], rel=1e-12)
                assert info["reward_placed"] == float(info["is_success"])
                assert info["reward_distance"] <= 0.0 and info["reward_yaw"] <= 0.0
        if reward_type == "dense":
            # Closer to the goal is better: the expert's last reward beats the first (block at the feeder).
            assert trace[-1][1] > trace[0][1] + 0.2

        # Vectorised, as HerReplayBuffer calls it: a batch of goals with a list (or an object array) of infos.
        achieved = np.stack([r[0] for r in records])
        desired = np.stack([r[1] for r in records])
        infos = [r[2] for r in records]
        expected = np.array([r[3] for r in records])
        batched = base.compute_reward(achieved, desired, infos)
        assert batched.shape == (len(records),)
        np.testing.assert_array_equal(batched, expected)
        np.testing.assert_array_equal(base.compute_reward(achieved, desired, np.array(infos, dtype=object)), expected)
        # A 2-D batch (envs x samples) keeps its shape.
        k = (len(records) // 2) * 2
        grid = base.compute_reward(achieved[:k].reshape(2, k // 2, GOAL), desired[:k].reshape(2, k // 2, GOAL),
                                   np.array(infos[:k], dtype=object).reshape(2, k // 2))
        np.testing.assert_array_equal(grid, expected[:k].reshape(2, k // 2))
    finally:
        env.close()


def test_relabelled_goals():
    env = make(reward_type="sparse")
    dense = JengaTowerEnv(reward_type="dense")
    try:
        obs, info = env.reset(seed=0)
        assert not info["block_settled"] and obs["achieved_goal"][5] == 0.0
        for _ in range(4):  # the feeder block rests, unheld, for more than release_steps
            obs, reward, *_, info = env.step(zero_action(env))
        assert info["block_settled"] and reward == -1.0
        ag, dg = obs["achieved_goal"], obs["desired_goal"]
        assert ag[5] == 1.0
        rew = env.unwrapped.compute_reward
        assert rew(ag, ag, info) == 0.0  # HER: desired = achieved counts
        assert rew(ag, dg, info) == -1.0
        # The sparse reward reads nothing from info.
        assert rew(ag, ag, {}) == 0.0 and rew(ag, dg, None) == -1.0
        # At its goal but not settled: no reward when the goal asks for a settled block ...
        unsettled = ag.copy()
        unsettled[5] = 0.0
        assert rew(unsettled, ag, info) == -1.0
        # ... but a relabelled goal of a held/moving block (settled 0) is reached.
        assert rew(unsettled, unsettled, info) == 0.0
        # Dense: at the goal only the reach term and the bonus remain; it needs info['reach_distance'].
        assert dense.compute_reward(ag, ag, info) == pytest.approx(1.0 - 0.5 * info["reach_distance"])
        with pytest.raises(KeyError, match="copy_info_dict"):
            dense.compute_reward(ag, ag, {})
        # Batched relabelling: desired = achieved for all.
        batch = np.stack([ag, dg, ag + np.float32(0.01), unsettled])
        np.testing.assert_array_equal(rew(batch, batch, [info] * 4), [0.0, 0.0, 0.0, 0.0])
        np.testing.assert_array_equal(rew(batch, np.stack([dg] * 4), [info] * 4), [-1.0, 0.0, -1.0, -1.0])
    finally:
        env.close()
        dense.close()


def test_goal_tolerances_in_compute_reward():
    env = JengaTowerEnv()
    try:
        info = {"block_settled": True, "reach_distance": 0.1}
        goal = np.array([0.0, 0.3, 0.1, 1.0, 0.0, 1.0], dtype=np.float32)

        def shifted(dx=0.0, dz=0.0, dyaw=0.0):
            g = goal.copy()
            g[0] += dx
            g[2] += dz
            g[3:5] = [math.cos(2 * dyaw), math.sin(2 * dyaw)]
            return g

        assert env.compute_reward(shifted(dx=0.0045), goal, info) == 0.0
        assert env.compute_reward(shifted(dx=0.0055), goal, info) == -1.0
        assert env.compute_reward(shifted(dz=-0.0028), goal, info) == 0.0
        assert env.compute_reward(shifted(dz=0.0032), goal, info) == -1.0
        assert env.compute_reward(shifted(dyaw=math.radians(4.5)), goal, info) == 0.0
        assert env.compute_reward(shifted(dyaw=math.radians(5.5)), goal, info) == -1.0
        assert env.compute_reward(shifted(dyaw=math.pi), goal, info) == 0.0  # half-turned block: same goal
    finally:
        env.close()


def test_dense_reward_weights():
    info = {"block_settled": True, "reach_distance": 0.1}
    goal = np.array([0.0, 0.3, 0.1, 1.0, 0.0, 1.0], dtype=np.float32)
    off = goal.copy()  # 4 mm off in x, 0.3 rad off in yaw: does not count
    off[0] += 0.004
    off[3:5] = [math.cos(0.6), math.sin(0.6)]
    for yaw_weight, reach_weight in ((0.01, 0.5), (0.2, 2.0), (0.0, 0.0)):
        env = JengaTowerEnv(reward_type="dense", dense_yaw_weight=yaw_weight, dense_reach_weight=reach_weight)
        try:
            expected = -0.004 - yaw_weight * 0.3 - reach_weight * 0.1
            assert env.compute_reward(off, goal, info) == pytest.approx(expected, abs=1e-6)
            # At the goal only the reach term and the placement bonus remain.
            assert env.compute_reward(goal, goal, info) == pytest.approx(1.0 - reach_weight * 0.1)
        finally:
            env.close()
    # The default weights are the documented 0.01 per rad and 0.5 per m.
    env = JengaTowerEnv(reward_type="dense")
    try:
        assert (env.dense_yaw_weight, env.dense_reach_weight) == (0.01, 0.5)
    finally:
        env.close()


def test_reward_terms_follow_the_weights():
    env = make(reward_type="dense", start_layers=2, dense_yaw_weight=0.3, dense_reach_weight=2.0)
    try:
        obs, info = env.reset(seed=0)
        assert set(REWARD_TERMS) <= set(info)  # the reset's info has the step's keys
        for _ in range(3):
            obs, reward, *_, info = env.step(zero_action(env))
            assert info["reward_reach"] == pytest.approx(-2.0 * info["reach_distance"], rel=1e-12)
            assert info["reward_yaw"] == pytest.approx(-0.3 * info["block_yaw_error"], abs=1e-6)
            assert sum(info[k] for k in REWARD_TERMS) == pytest.approx(reward, abs=1e-12)
    finally:
        env.close()


# --------------------------------------------------------------------------- feeder and physics configs


def test_feeder_argument():
    env = JengaTowerEnv(start_layers=0, feeder={"position": [-0.2, 0.3], "jitter_xy": 0.0, "jitter_yaw": 0.0})
    try:
        obs, _ = env.reset(seed=0)
        assert env.scene.feeder == FeederConfig(position=(-0.2, 0.3), jitter_xy=0.0, jitter_yaw=0.0)
        np.testing.assert_allclose(obs["achieved_goal"][:2], [-0.2, 0.3], atol=2e-4)
    finally:
        env.close()
    # The shorthands replace the feeder's jitter; what they leave alone keeps the feeder's value.
    env = JengaTowerEnv(feeder=FeederConfig(jitter_xy=0.02, jitter_yaw=0.1), feeder_jitter_xy=0.0)
    try:
        assert (env.scene.feeder.jitter_xy, env.scene.feeder.jitter_yaw) == (0.0, 0.1)
    finally:
        env.close()
    env = JengaTowerEnv()
    try:
        assert env.scene.feeder == FeederConfig()
    finally:
        env.close()


def test_env_spec_json_round_trip():
    kwargs = {"reward_type": "dense", "dense_reach_weight": 1.0, "start_layers": 3,
              "feeder": {"jitter_xy": 0.0, "jitter_yaw": 0.0}, "physics": {"solver_iterations": 40}}
    env = make(**kwargs)
    try:
        spec = gym.envs.registration.EnvSpec.from_json(env.spec.to_json())
        assert spec.kwargs == kwargs
        again = gym.make(spec)
        try:
            obs_a, _ = env.reset(seed=4)
            obs_b, _ = again.reset(seed=4)
            assert_obs_equal(obs_a, obs_b)
            assert again.unwrapped.scene.physics.solver_iterations == 40
        finally:
            again.close()
    finally:
        env.close()


# --------------------------------------------------------------------------- info, termination, truncation


def test_info_keys_and_values():
    env = make(start_layers=3)
    try:
        obs, info = env.reset(seed=0)
        assert INFO_KEYS <= set(info)
        assert info["is_success"] is False and info["blocks_placed"] == 0 and info["blocks_to_place"] == 1
        assert info["placement_errors"] == [] and info["collapsed"] is False and info["tower_stood"] is None
        assert info["disturbance"] == 0.0 and 0.0 <= info["tower_drift"] < 1e-3
        assert info["block_held"] is False
        # The reach distance is the tool's distance to the block's top.
        o = obs["observation"]
        top = obs_field(o, "block_position") + np.array([0, 0, 0.0075])
        reach = float(np.linalg.norm(top - obs_field(o, "tool_position")))
        assert info["reach_distance"] == pytest.approx(reach, abs=1e-5)
        obs, reward, terminated, truncated, info = env.step(zero_action(env))
        assert INFO_KEYS <= set(info)
        assert info["sim_time"] == pytest.approx(1 / 24, rel=1e-6)
        assert isinstance(info["is_success"], bool) and isinstance(info["collapsed"], bool)
    finally:
        env.close()


@pytest.mark.parametrize("mode", MODES)
def test_expert_episode_terminates_on_success(mode):
    env = make(action_mode=mode, start_layers=6)
    try:
        _, trace = expert_episode(env, seed=7)
        obs, reward, terminated, truncated, info = trace[-1]
        assert terminated and not truncated
        assert info["is_success"] and info["blocks_placed"] == 1 and reward == 0.0
        assert not any(t[2] or t[3] for t in trace[:-1])
        assert not any(t[4]["is_success"] for t in trace[:-1])
        # At some point the block was held, and it ended unheld, at rest, in its slot.
        assert any(t[4]["block_held"] for t in trace)
        assert not info["block_held"] and info["block_settled"]
        (errors,) = info["placement_errors"]
        assert set(errors) == {"xy", "z", "yaw"}
        assert errors["xy"] < CRITERIA.xy_tolerance and abs(errors["z"]) < CRITERIA.z_tolerance
        assert errors["yaw"] < CRITERIA.yaw_tolerance
        assert info["disturbance"] <= CRITERIA.disturbance_tolerance and not info["collapsed"]
        assert np.linalg.norm(obs["achieved_goal"][:3] - obs["desired_goal"][:3]) < 0.006
    finally:
        env.close()


def test_multi_block_episode_moves_to_the_next_slot():
    env = make(blocks_per_episode=2, start_layers=2)
    try:
        (obs0, info0), trace = expert_episode(env, seed=0, max_steps=500)
        slots = [t[4]["slot"] for t in trace]
        assert info0["slot"] == 6 and slots[-1] == 7 and sorted(set(slots)) == [6, 7]
        placed = [t[4]["blocks_placed"] for t in trace]
        assert placed == sorted(placed) and placed[-1] == 2
        first = next(k for k, t in enumerate(trace) if t[4]["blocks_placed"] == 1)
        assert not trace[first][2]  # not the end of the episode yet
        assert trace[-1][2] and trace[-1][4]["is_success"]
        assert len(trace[-1][4]["placement_errors"]) == 2
        # The placing step still shows the placed block, settled in its goal, with the reward 0 ...
        obs, reward = trace[first][0], trace[first][1]
        assert reward == 0.0 and obs["achieved_goal"][5] == 1.0
        np.testing.assert_allclose(obs["achieved_goal"][:3], obs["desired_goal"][:3], atol=0.005)
        # ... then the new block is back at the feeder and the goal is the next slot.
        obs = trace[first + 1][0]
        assert obs["achieved_goal"][0] < -0.2
        np.testing.assert_allclose(obs["desired_goal"][:3], LAYOUT.block_center(2, 1)[0], atol=1e-6)
    finally:
        env.close()


def test_truncation_at_max_episode_steps():
    env = JengaTowerEnv(steps_per_block=5)
    try:
        for _ in range(2):  # and again after a reset
            env.reset(seed=0)
            flags = [env.step(zero_action(env))[2:4] for _ in range(5)]
            assert flags == [(False, False)] * 4 + [(False, True)]
    finally:
        env.close()
    wrapped = make(max_episode_steps=5)  # gymnasium's TimeLimit
    try:
        wrapped.reset(seed=0)
        flags = [wrapped.step(zero_action(wrapped))[3] for _ in range(5)]
        assert flags == [False] * 4 + [True]
    finally:
        wrapped.close()


def test_default_limit_is_200_per_block():
    for blocks in (1, 3, 54):
        env = JengaTowerEnv(blocks_per_episode=blocks, start_layers=0)
        assert env.max_episode_steps == 200 * blocks
        env.close()
    env = make()
    try:
        env.reset(seed=0)
        truncated = [env.step(zero_action(env))[3] for _ in range(200)]
        assert not any(truncated[:-1]) and truncated[-1]
    finally:
        env.close()


def test_steps_per_block_above_default_through_make():
    env = make(steps_per_block=210)  # the env's own limit, which gym.make passes through
    try:
        env.reset(seed=0)
        truncated = [env.step(zero_action(env))[3] for _ in range(210)]
        assert not any(truncated[:-1]) and truncated[-1]
    finally:
        env.close()


# --------------------------------------------------------------------------- cartesian workspace clipping


def joint_angles(obs) -> np.ndarray:
    return obs_field(obs["observation"], "joint_angles")


@pytest.mark.parametrize("direction", [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (-1, -1, 1), (1, -1, 0)])
def test_pushing_out_of_the_workspace_is_clipped(direction):
    env = JengaTowerEnv(start_layers=0)
    lo, hi = np.array(SPEC.q_min), np.array(SPEC.q_max)
    try:
        obs, _ = env.reset(seed=0)
        tools = []
        for k in range(60):
            obs, *_ = env.step(np.array([*direction, 1.0 if k % 20 < 10 else -1.0, -1.0], dtype=np.float32))
            q = joint_angles(obs)
            assert np.all(q >= lo - math.radians(1.0)) and np.all(q <= hi + math.radians(1.0)), np.degrees(q)
            goal = obs_field(obs["observation"], "joint_goal")
            assert np.all(goal >= lo - 1e-6) and np.all(goal <= hi + 1e-6)
            tools.append(obs_field(obs["observation"], "tool_position"))
        tools = np.array(tools)
        # Within reach of the arm (d2 + d3 + the wrist), above the table, and it came to a stop.
        assert np.all(np.linalg.norm(tools - [0, 0, SPEC.d1], axis=1) < SPEC.d2 + SPEC.d3 + SPEC.d4 + SPEC.d5)
        assert np.all(tools[:, 2] > -0.002)
        assert np.linalg.norm(tools[-1] - tools[-5]) < 0.005
        # The target stays within 40 mm of the tool (no wind-up).
        target = obs_field(obs["observation"], "target_tool_position")
        assert np.linalg.norm(target - tools[-1]) <= 0.04 + 2e-3
        # The arm moved along the push.
        moved = tools[-1] - tools[0]
        assert float(np.dot(moved, np.array(direction, dtype=float))) > 0.0
    finally:
        env.close()


def test_pushing_down_stops_at_the_table():
    env = JengaTowerEnv(start_layers=0)
    try:
        obs, _ = env.reset(seed=0)
        z0 = obs_field(obs["observation"], "tool_position")[2]
        for _ in range(60):
            obs, *_ = env.step(np.array([0, 0, -1, 0, -1], dtype=np.float32))
            assert obs_field(obs["observation"], "tool_position")[2] > -0.002
            assert obs_field(obs["observation"], "target_tool_position")[2] >= -1e-6
        tool = obs_field(obs["observation"], "tool_position")
        assert z0 > 0.25 and 0.0 - 0.002 <= tool[2] < 0.005
    finally:
        env.close()


@pytest.mark.parametrize("mode", MODES)
def test_random_full_scale_actions_never_raise(mode):
    env = JengaTowerEnv(action_mode=mode, start_layers=0)
    lo, hi = np.array(SPEC.q_min), np.array(SPEC.q_max)
    rng = np.random.default_rng(0)
    try:
        env.reset(seed=0)
        for k in range(120):
            if k % 10 == 0:
                signs = rng.choice([-1.0, 1.0], size=env.action_space.shape)
            obs, reward, terminated, truncated, info = env.step(signs.astype(np.float32))
            q = joint_angles(obs)
            assert np.all(q >= lo - math.radians(1.5)) and np.all(q <= hi + math.radians(1.5))
            assert np.all(np.isfinite(obs["observation"]))
            if terminated or truncated:
                env.reset(seed=k)
    finally:
        env.close()


# --------------------------------------------------------------------------- rendering


def test_rgb_array_render():
    env = make(render_mode="rgb_array", render_size=(64, 48))
    try:
        env.reset(seed=0)
        frame = env.render()
        assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
        assert frame.std() > 5.0 and len(np.unique(frame.reshape(-1, 3), axis=0)) > 10
        for _ in range(15):
            env.step(np.array([1, 0, -1, 0, -1], dtype=np.float32))
        assert np.abs(env.render().astype(int) - frame.astype(int)).max() > 0  # the arm moved in the picture
    finally:
        env.close()


def test_no_render_mode_returns_none():
    env = make()
    try:
        env.reset(seed=0)
        assert env.unwrapped.render() is None
    finally:
        env.close()


def test_human_render_without_display_raises():
    code = (
        "import gymnasium, jenga_gym\n"
        "try:\n"
        "    gymnasium.make('JengaTower-v0', render_mode='human')\n"
        "except RuntimeError as e:\n"
        "    print('RuntimeError:', e)\n"
        "else:\n"
        "    print('no error')\n"
    )
    result = run_subprocess(code, unset=("DISPLAY", "WAYLAND_DISPLAY"))
    assert result.returncode == 0, result.stderr
    assert "RuntimeError:" in result.stdout and "DISPLAY" in result.stdout


# --------------------------------------------------------------------------- closing


def test_make_close_cycles_leave_no_connection():
    probe = p.connect(p.DIRECT)
    p.disconnect(probe)
    ids = []
    for _ in range(200):
        env = make()
        world = env.unwrapped.scene.world
        cid = world.client
        assert p.isConnected(cid)
        ids.append(cid)
        env.close()
        assert world.client == -1 and not world.connected
        assert not p.isConnected(cid)
    env = make()
    env.reset(seed=0)
    env.close()
    env.close()  # closing twice is harmless
    after = p.connect(p.DIRECT)
    try:
        assert after <= probe  # the freed slots are reused: nothing leaked
        assert max(ids) <= probe
    finally:
        p.disconnect(after)


def test_start_held_curriculum():
    """Episodes may start with the block in the cup above its slot; the default starts at the feeder."""
    env = make(start_held=1.0, start_layers=4)
    try:
        obs, info = env.reset(seed=3)
        assert info["block_held"] and obs_field(obs["observation"], "suction_on_held").tolist() == [1.0, 1.0]
        above = -obs_field(obs["observation"], "slot_minus_block")
        assert np.hypot(*above[:2]) <= 0.0285 and 0.02 <= above[2] <= 0.065
        # The vacuum switched off: the block is released.
        obs, _, _, _, info = env.step(np.r_[np.zeros(4), -1.0])
        assert not info["block_held"] and obs_field(obs["observation"], "suction_on_held").tolist() == [0.0, 0.0]
        obs, info = env.reset(seed=3, options={"start_held": False})
        assert not info["block_held"]
        assert obs_field(obs["observation"], "block_position")[0] < -0.2  # at the feeder
    finally:
        env.close()
    default = make()
    try:
        assert not any(default.reset(seed=s)[1]["block_held"] for s in range(5))
        # Reachable on every layer, the top ones included (the arm cannot reach 6 cm above them).
        for seed in range(36):
            obs, info = default.reset(seed=seed, options={"start_held": True, "start_layers": seed % 18})
            assert info["block_held"]
    finally:
        default.close()
    for bad in (-0.1, 1.5, True, "yes"):
        with pytest.raises(ValueError, match="start_held must be a probability"):
            JengaTowerEnv(start_held=bad).close()


def test_start_mid_build_at_any_slot_with_the_arm_as_a_release_leaves_it():
    """start_partial_layer starts at every slot of a layer; start_pose="released" puts the empty cup just over
    the last built block, turned to its heading, without moving the tower; the expert goes on from there."""
    env = make(start_partial_layer=True, start_pose="released")
    expert = ScriptedExpert.for_env(env)
    in_layer = set()
    try:
        for seed in range(24):
            obs, info = env.reset(seed=seed)
            built, layers = info["start_blocks"], info["start_layers"]
            assert info["slot"] == built and 3 * layers <= built <= 3 * layers + 2, (seed, info)
            in_layer.add(built % 3)
            o = obs["observation"]
            assert not info["block_held"] and obs_field(o, "suction_on_held").tolist() == [0.0, 0.0]
            assert np.abs(obs_field(o, "joint_velocities")).max() < 1e-3  # at rest
            tool = obs_field(o, "tool_position")
            if built == 0:
                assert tool == pytest.approx((-0.09, 0.24, 0.30), abs=1e-3)  # nothing let go yet: home
                continue
            top, yaw = LAYOUT.slot_pose(*LAYOUT.slot_of(built - 1))
            assert tool == pytest.approx(top + np.array([0.0, 0.0, 0.005]), abs=1e-3), seed
            assert info["disturbance"] < 1e-3 and not info["collapsed"]
        assert in_layer == {0, 1, 2}
        obs, info = env.reset(seed=7, options={"start_layers": 9})
        assert info["start_blocks"] in (27, 28, 29)
        for _ in range(200):
            obs, _, terminated, truncated, info = env.step(expert.predict(obs)[0])
            if terminated or truncated:
                break
        assert info["is_success"]
    finally:
        env.close()
    # Room for the episode's blocks is kept: 54 blocks from an empty table leave none for a partial layer.
    whole = make(start_partial_layer=True, start_pose="released", blocks_per_episode=54, start_layers=0)
    try:
        assert {whole.reset(seed=s)[1]["start_blocks"] for s in range(4)} == {0}
    finally:
        whole.close()
    # The defaults are unchanged: whole layers only, from home.
    default = make()
    try:
        assert {default.reset(seed=s)[1]["start_blocks"] % 3 for s in range(12)} == {0}
    finally:
        default.close()
    with pytest.raises(ValueError, match="start_pose must be one of"):
        JengaTowerEnv(start_pose="above")
    with pytest.raises(ValueError, match="start_partial_layer must be True or False"):
        JengaTowerEnv(start_partial_layer="yes")


def test_start_mid_build_same_seed_same_episode():
    kwargs = {"start_partial_layer": True, "start_pose": "released"}
    a, b = make(**kwargs), make(**kwargs)
    try:
        for seed in (2, 9):
            oa, ia = a.reset(seed=seed)
            ob, ib = b.reset(seed=seed)
            assert_obs_equal(oa, ob)
            assert_info_equal(ia, ib)
            action = np.r_[0.3, -0.2, 0.5, 0.1, -1.0].astype(np.float32)
            for _ in range(10):
                step_a, step_b = a.step(action), b.step(action)
                assert_obs_equal(step_a[0], step_b[0])
                assert step_a[1:4] == step_b[1:4]
    finally:
        a.close()
        b.close()


def test_arm_argument_and_its_deprecated_spec_alias():
    long_arm = ArmSpec(d2=0.22, d3=0.27)
    env = JengaTowerEnv(arm=long_arm)
    try:
        assert env.arm is long_arm and env.spec_arm is long_arm
    finally:
        env.close()
    with pytest.warns(DeprecationWarning, match="arm="):
        env = JengaTowerEnv(spec=long_arm)
    try:
        assert env.arm is long_arm
    finally:
        env.close()
    with pytest.raises(ValueError, match="arm= only"):
        JengaTowerEnv(arm=long_arm, spec=long_arm)


def test_info_says_whether_the_episode_completes_the_tower():
    for layers, blocks, completes in ((17, 3, True), (17, 1, False), (0, 1, False)):
        env = JengaTowerEnv(start_layers=layers, blocks_per_episode=blocks)
        try:
            _, info = env.reset(seed=0)
            assert info["completes_tower"] is completes
        finally:
            env.close()


@pytest.mark.parametrize("limit", [0, 5])
def test_a_tower_left_disturbed_ends_the_episode_only_when_asked(limit):
    """Knock a top block 8 mm along its long axis (nothing beside it there): with end_when_disturbed N the episode
    ends as a failure after N disturbed steps; by default it runs on toward its time limit, as before."""
    env = JengaTowerEnv(start_layers=2, end_when_disturbed=limit)
    obs, info = env.reset(seed=3)
    assert info["disturbed"] is False
    _knock_top_block(env)
    hold = np.zeros(env.action_space.shape, dtype=np.float32)
    hold[-1] = -1.0
    steps = 0
    while steps < 10:
        obs, _, terminated, truncated, info = env.step(hold)
        steps += 1
        assert info["disturbance"] > CRITERIA.disturbance_tolerance
        if terminated:
            break
    if limit:
        assert terminated and steps == limit and info["disturbed"] and not info["is_success"]
        assert not info["collapsed"]
    else:
        assert not terminated and not truncated and info["disturbed"] is False
    env.close()


def _knock_top_block(env: JengaTowerEnv) -> None:
    """Push the middle block of layer 1 (under nothing) 8 mm along its long axis: the tower is disturbed."""
    c = env.scene.world.client
    body = env.scene.blocks.bodies[5]
    position, quaternion = p.getBasePositionAndOrientation(body, physicsClientId=c)
    axis = np.array(p.getMatrixFromQuaternion(quaternion)).reshape(3, 3)[:, 0]
    p.resetBasePositionAndOrientation(body, np.asarray(position) + 0.008 * axis, quaternion, physicsClientId=c)


@pytest.mark.parametrize("reward_type", ["dense", "sparse"])
@pytest.mark.parametrize("penalty", [0.0, 1.0])
def test_a_failed_episode_costs_every_step_left(penalty, reward_type):
    """With a failure penalty, ending the episode in a failure is never a way out of the reward's costs: the
    last step loses the penalty for every step left to the time limit, whatever goal HER relabels it with
    (and compute_reward agrees)."""
    env = JengaTowerEnv(start_layers=2, end_when_disturbed=3, reward_type=reward_type, failure_penalty=penalty)
    obs, info = env.reset(seed=3)
    assert info["failure_steps_left"] == 0 and info["reward_failure"] == 0.0
    _knock_top_block(env)
    hold = np.zeros(env.action_space.shape, dtype=np.float32)
    hold[-1] = -1.0
    rewards = []
    for _ in range(3):
        obs, reward, terminated, _, info = env.step(hold)
        rewards.append(reward)
    steps_left = env.max_episode_steps - 3
    assert terminated and info["disturbed"] and info["failure_steps_left"] == steps_left
    assert info["reward_failure"] == pytest.approx(-penalty * steps_left)
    assert sum(info[k] for k in REWARD_TERMS) == pytest.approx(rewards[-1], abs=1e-12)
    assert env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info) == rewards[-1]
    assert rewards[-1] < -190 * penalty  # the step before: a few centimetres' worth
    if reward_type == "sparse":
        assert rewards == [-1.0, -1.0, -1.0 - penalty * steps_left]
        reached = obs["achieved_goal"].copy()
        reached[5] = 0.0  # a relabelled goal: the held block's own pose, which it reaches
        assert env.compute_reward(reached, reached, info) == -penalty * steps_left
        if penalty:
            with pytest.raises(KeyError, match="copy_info_dict=True"):  # HerReplayBuffer's infos without it
                env.compute_reward(obs["achieved_goal"][None], obs["desired_goal"][None], [{}])
        else:
            assert env.compute_reward(obs["achieved_goal"][None], obs["desired_goal"][None], [{}]) == [-1.0]
    env.close()


def test_end_when_disturbed_is_checked():
    with pytest.raises(ValueError, match=r"end_when_disturbed must be an int in \[0, 100000\] \(control steps; 0: "
                                         r"never\), got -1"):
        JengaTowerEnv(end_when_disturbed=-1)


@pytest.mark.parametrize("release_steps", [1, 3])
def test_the_vacuum_lets_go_once_its_command_is_off_release_steps_in_a_row(release_steps):
    env = JengaTowerEnv(start_layers=2, start_held=1.0, release_steps=release_steps)
    _, info = env.reset(seed=5)
    assert info["block_held"]

    def command(on: bool) -> bool:
        action = np.zeros(env.action_space.shape, dtype=np.float32)
        action[-1] = 1.0 if on else -1.0
        return env.step(action)[4]["block_held"]

    assert [command(False) for _ in range(release_steps - 1)] == [True] * (release_steps - 1)
    if release_steps > 1:
        assert command(True)  # the command back on: the count starts again
        assert [command(False) for _ in range(release_steps - 1)] == [True] * (release_steps - 1)
    assert not command(False)
    env.close()


def test_the_expert_waits_for_the_vacuum_to_vent():
    """With a vacuum that takes 5 steps to let go, the expert still places every block, 4 steps later."""
    steps = {}
    for release_steps in (1, 5):
        env = gym.make("JengaPlace-v1", release_steps=release_steps)
        expert = ScriptedExpert.for_env(env.unwrapped)
        results = [run_episode(expert, env, 1000 + i, {"start_layers": 3 * i}) for i in range(3)]
        assert all(r.success for r in results)
        steps[release_steps] = [r.steps for r in results]
        env.close()
    assert steps[5] == [n + 4 for n in steps[1]]


def test_release_steps_is_checked():
    with pytest.raises(ValueError, match=r"release_steps must be an int in \[1, 50\] \(control steps\), got 0"):
        JengaTowerEnv(release_steps=0)


def test_a_drop_ends_the_episode_and_costs_only_the_goal_it_misses():
    """end_when_released: a block let go off its slot ends the episode once it rests; the step loses what
    the steps left would, unless the goal is where it came to rest (HER's relabelling)."""
    ends = {}
    for end_when_released in (False, True):
        env = gym.make("JengaPlace-v1", end_when_released=end_when_released)
        obs, _ = env.reset(seed=3)
        let_go = np.zeros(env.action_space.shape, dtype=np.float32)
        let_go[-1] = -1.0
        step, terminated, truncated = 0, False, False
        while step < 39 and not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(let_go)
            step += 1
        ends[end_when_released] = (step, terminated, info["dropped"])
        if end_when_released:
            left = env.unwrapped.max_episode_steps - step
            assert info["drop_steps_left"] == left and info["failure_steps_left"] == 0 and not info["is_success"]
            assert reward == -1.0 - left
            assert env.unwrapped.compute_reward(obs["achieved_goal"], obs["desired_goal"], info) == reward
            assert env.unwrapped.compute_reward(obs["achieved_goal"], obs["achieved_goal"], info) == 0.0
        env.close()
    assert ends[True][1:] == (True, True) and ends[True][0] < 20
    assert ends[False] == (39, False, False)  # without it the episode runs on


def test_a_block_never_held_is_not_dropped():
    """At the feeder the block rests out of the cup from the start: no drop until the cup has held it."""
    env = gym.make("JengaPickAndPlace-v1", end_when_released=True)
    env.reset(seed=0)
    still = np.zeros(env.action_space.shape, dtype=np.float32)
    still[-1] = -1.0
    for _ in range(15):
        _, _, terminated, truncated, info = env.step(still)
        assert not (terminated or truncated or info["dropped"])
    env.close()


def test_the_expert_builds_the_same_episodes_when_a_release_ends_them():
    results = {}
    for end_when_released in (False, True):
        for env_id, seeds in (("JengaPlace-v1", range(4)), ("JengaPickAndPlace-v1", range(2))):
            env = gym.make(env_id, end_when_released=end_when_released)
            expert = ScriptedExpert.for_env(env.unwrapped)
            results[env_id, end_when_released] = [(r.success, r.steps)
                                                   for r in (run_episode(expert, env, 200 + s, None) for s in seeds)]
            env.close()
    for env_id in ("JengaPlace-v1", "JengaPickAndPlace-v1"):
        assert results[env_id, True] == results[env_id, False]
        assert all(success for success, _ in results[env_id, True])


def test_end_when_released_is_checked():
    with pytest.raises(ValueError, match=r"end_when_released must be True or False, got 'yes'"):
        JengaTowerEnv(end_when_released="yes")
