"""Tests of the scripted IK expert (agents/scripted.py) on ``JengaTower-v0``."""

from __future__ import annotations

import dataclasses
import math
import re

import gymnasium as gym
import numpy as np
import pytest

from agents.policies import load_policy
from agents.scripted import ExpertSettings, ScriptedExpert, main
from jenga_gym import ENV_ID
from jenga_gym.envs.jenga_tower import obs_field
from jenga_gym.envs.observation import OBSERVATION_SLICES
from jenga_gym.kinematics import ArmSpec
from jenga_gym.success import CRITERIA
from jenga_gym.tower import BlockSpec, TowerLayout


def run_episode(env, expert, seed: int, start_layers: int | None = None, force_release_at: int | None = None):
    """One episode with the expert; ``force_release_at``: switch the vacuum off at that step of holding.

    :return: (steps, last info, terminated, truncated)
    """
    options = None if start_layers is None else {"start_layers": start_layers}
    obs, info = env.reset(seed=seed, options=options)
    held_steps = 0
    steps = 0
    while True:
        action, state = expert.predict(obs)
        assert state is None
        assert env.action_space.contains(action)
        if obs_field(obs["observation"], "suction_on_held")[1] > 0.5:
            held_steps += 1
            if held_steps == force_release_at:
                action = action.copy()
                action[-1] = -1.0
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        if terminated or truncated:
            return steps, info, terminated, truncated


# --------------------------------------------------------------------------- predict


def test_bad_action_mode_raises():
    with pytest.raises(ValueError, match=r"action_mode must be one of \['cartesian', 'joint'\]"):
        ScriptedExpert("polar")


@pytest.mark.parametrize("mode", ["cartesian", "joint"])
def test_predict_returns_actions_in_the_action_space(mode):
    env = gym.make(ENV_ID, action_mode=mode, start_layers=3)
    expert = ScriptedExpert(mode)
    try:
        obs, _ = env.reset(seed=0)
        for _ in range(20):
            action, state = expert.predict(obs)
            assert state is None
            assert isinstance(action, np.ndarray) and action.dtype == np.float32
            assert action.shape == env.action_space.shape
            assert env.action_space.contains(action)
            obs, *_ = env.step(action)
        # The state is passed through, as for a recurrent SB3 policy; deterministic flag accepted.
        marker = object()
        action2, state = expert.predict(obs, state=marker, episode_start=np.array([False]), deterministic=False)
        assert state is marker
        np.testing.assert_array_equal(action2, expert.predict(obs)[0])
        # A raw observation vector works too.
        np.testing.assert_array_equal(expert.predict(obs["observation"])[0], action2)
    finally:
        env.close()


@pytest.mark.parametrize("mode", ["cartesian", "joint"])
def test_first_action_heads_for_the_block_vacuum_off(mode):
    env = gym.make(ENV_ID, action_mode=mode, start_layers=0)
    expert = ScriptedExpert(mode)
    try:
        obs, _ = env.reset(seed=1)
        before = np.linalg.norm(obs_field(obs["observation"], "block_minus_tool")[:2])
        for _ in range(15):
            action, _ = expert.predict(obs)
            assert action[-1] == -1.0  # no vacuum while approaching
            obs, *_ = env.step(action)
        after = np.linalg.norm(obs_field(obs["observation"], "block_minus_tool")[:2])
        assert after < before - 0.03
    finally:
        env.close()


def test_batched_observations_give_batched_actions():
    envs = [gym.make(ENV_ID, start_layers=k) for k in (0, 8, 16)]
    expert = ScriptedExpert("cartesian")
    try:
        singles = []
        for seed, env in enumerate(envs):
            obs, _ = env.reset(seed=seed)
            for _ in range(seed * 12):  # different phases of the task
                obs, *_ = env.step(expert.predict(obs)[0])
            singles.append(obs)
        batch = {k: np.stack([o[k] for o in singles]) for k in singles[0]}
        actions, state = expert.predict(batch)
        assert actions.shape == (3, 5) and actions.dtype == np.float32 and state is None
        for o, a in zip(singles, actions, strict=True):
            np.testing.assert_array_equal(a, expert.predict(o)[0])
        assert not np.allclose(actions[0], actions[2])
        assert expert.predict(batch["observation"])[0].shape == (3, 5)
    finally:
        for env in envs:
            env.close()


LONG_ARM = ArmSpec(d2=0.22, d3=0.27)
TALL_BLOCKS = TowerLayout(block=BlockSpec(height=0.02), n_layers=12)


def test_for_env_takes_the_action_mode_arm_and_tower():
    from stable_baselines3.common.vec_env import DummyVecEnv

    env = gym.make(ENV_ID, action_mode="joint", arm=LONG_ARM, layout=TALL_BLOCKS)
    try:
        for expert in (ScriptedExpert.for_env(env), load_policy("scripted", env)):
            assert isinstance(expert, ScriptedExpert)
            assert expert.action_mode == "joint" and expert.spec == LONG_ARM and expert.layout == TALL_BLOCKS
            assert expert.settings == ExpertSettings()
    finally:
        env.close()
    settings = ExpertSettings(approach_height=0.05)
    venv = DummyVecEnv([lambda: gym.make(ENV_ID, action_mode="joint", arm=ArmSpec.table2())] * 2)
    try:
        expert = ScriptedExpert.for_env(venv, settings)  # through get_attr
        assert expert.action_mode == "joint" and expert.spec == ArmSpec.table2() and expert.settings is settings
        assert expert.layout == TowerLayout()
    finally:
        venv.close()
    gym_venv = gym.vector.SyncVectorEnv([lambda: gym.make(ENV_ID, arm=LONG_ARM)])
    try:
        assert ScriptedExpert.for_env(gym_venv).spec == LONG_ARM
    finally:
        gym_venv.close()


def test_for_env_refuses_a_vector_env_of_different_arms():
    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda: gym.make(ENV_ID), lambda: gym.make(ENV_ID, arm=LONG_ARM)])
    try:
        with pytest.raises(ValueError, match="differ in 'arm'"):
            ScriptedExpert.for_env(venv)
    finally:
        venv.close()


@pytest.mark.parametrize("spec", [LONG_ARM, ArmSpec.table2()], ids=["d2=0.22,d3=0.27", "table2"])
@pytest.mark.parametrize("how", ["for_env", "load_policy"])
def test_joint_mode_expert_places_blocks_on_the_envs_arm(spec, how):
    # With the default arm's IK instead, the joint goals it sends miss on the long arm (0 of 3).
    # Table 2's wider q3, q4 limits are never needed here: that case checks the fix breaks nothing.
    env = gym.make(ENV_ID, action_mode="joint", arm=spec)
    expert = ScriptedExpert.for_env(env) if how == "for_env" else load_policy("scripted", env)
    try:
        for seed, layers in ((0, 0), (1, 9)):
            steps, info, terminated, _ = run_episode(env, expert, seed=seed, start_layers=layers)
            assert terminated and info["is_success"] and info["blocks_placed"] == 1, (seed, layers)
            (errors,) = info["placement_errors"]
            assert errors["xy"] < 0.002 and errors["yaw"] < math.radians(1), errors
    finally:
        env.close()


# --------------------------------------------------------------------------- settings


def test_default_settings_are_the_documented_defaults():
    s = ExpertSettings()
    assert s.approach_height == 0.04 and s.carry_clearance == 0.03 and s.release_band == (-0.0005, 0.0025)
    assert s.pick_yaw == pytest.approx(math.radians(3)) and s.place_yaw == pytest.approx(math.radians(2))
    assert s.grasp_headings == 36
    assert ScriptedExpert().settings == s
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.approach_height = 0.1  # type: ignore[misc]


@pytest.mark.parametrize("name, value, message", [
    ("approach_height", -0.01, r"approach_height must be a distance in \[0, 0.5\] m, got -0.01"),
    ("tower_radius", float("nan"), "tower_radius must be a distance"),
    ("press_depth", 1.0, "press_depth must be a distance"),
    ("slow_step", 0.0, "slow_step must be > 0"),
    ("pick_yaw", 0.0, r"pick_yaw must be an angle in \(0, pi/2\] rad"),
    ("placed_yaw", 2.0, "placed_yaw must be an angle"),
    ("release_band", (0.002, 0.001), "release_band must be"),
    ("release_band", (0.001,), "release_band must be"),
    ("grasp_headings", 0, r"grasp_headings must be an int in \[1, 3600\]"),
    ("grasp_headings", 3.5, "grasp_headings must be an int"),
    ("grasp", "smooth", r"grasp must be one of \['balanced', 'continuous'\], got 'smooth'"),
    ("descent", "smooth", r"descent must be one of \['gated', 'graded'\], got 'smooth'"),
    ("release_xy", True, "release_xy must be a distance"),
])
def test_bad_settings_are_refused(name, value, message):
    with pytest.raises(ValueError, match=message):
        ExpertSettings(**{name: value})


def test_graded_descent_needs_room_to_slow_down():
    with pytest.raises(ValueError, match=r"place_xy_descending must be < off_target_xy = 0.008 m, got 0.008"):
        ExpertSettings(descent="graded", off_target_xy=0.008)
    ExpertSettings(descent="gated", off_target_xy=0.008)  # the gated descent has no such band


def test_settings_from_a_yaml_entry():
    assert ExpertSettings.from_yaml(None) == ExpertSettings()
    assert ExpertSettings.from_yaml({"grasp": "continuous"}) == ExpertSettings(grasp="continuous")
    with pytest.raises(ValueError, match=r"unknown expert setting\(s\) \['grip'\]; valid: \['approach_height'"):
        ExpertSettings.from_yaml({"grip": "continuous"})
    with pytest.raises(ValueError, match="expert must be a mapping of ExpertSettings fields, got 'continuous'"):
        ExpertSettings.from_yaml("continuous")


def _pick_q5(expert: ScriptedExpert, slot: int, jitter_yaw: np.ndarray) -> np.ndarray:
    """q5 (rad) at the pick for the feeder's block at its nominal position turned by each ``jitter_yaw``."""
    layout, feeder = expert.layout, expert.feeder
    position, slot_yaw = layout.slot_pose(*layout.slot_of(slot))
    q1_slot = math.atan2(-position[0], position[1])
    q1_pick = math.atan2(-feeder.position[0], feeder.position[1])
    out = []
    for dyaw in jitter_yaw:
        block_yaw = feeder.yaw + dyaw
        grasp = expert._grasp_offset(block_yaw, slot_yaw, q1_pick, q1_slot)
        q5_pick = expert._folded_q5(block_yaw + grasp, q1_pick)
        # Both rules balance q5's margins at the pick and at the slot (to the balanced rule's 5 deg steps).
        assert expert._q5_margin(block_yaw + grasp, q1_pick) == pytest.approx(
            expert._q5_margin(slot_yaw + grasp, q1_slot), abs=math.radians(5))
        out.append(q5_pick)
    return np.array(out)


@pytest.mark.parametrize("slot", [0, 4])  # an even layer (the tie) and an odd one
def test_continuous_grasp_follows_the_feeder_jitter_smoothly(slot):
    jitter = np.radians(np.linspace(-15.0, 15.0, 121))  # the feeder's default yaw jitter, 0.25 deg apart
    continuous = _pick_q5(ScriptedExpert("joint", settings=ExpertSettings(grasp="continuous")), slot, jitter)
    assert np.max(np.abs(np.diff(continuous))) < math.radians(0.5)
    balanced = _pick_q5(ScriptedExpert("joint"), slot, jitter)
    if slot == 0:  # the tie: the balanced rule's q5 jumps by about 90 deg inside the jitter
        assert np.max(np.abs(np.diff(balanced))) > math.radians(80)


def test_continuous_expert_builds_an_even_layer_in_joint_mode():
    env = gym.make(ENV_ID, action_mode="joint", blocks_per_episode=3, start_layers=0)
    try:
        expert = ScriptedExpert.for_env(env, ExpertSettings(grasp="continuous"))
        assert expert.feeder == env.unwrapped.feeder
        for seed in (0, 1):
            _, info, terminated, _ = run_episode(env, expert, seed)
            assert terminated and info["is_success"] and info["blocks_placed"] == 3
    finally:
        env.close()


def test_bad_constructor_arguments_are_refused():
    with pytest.raises(TypeError, match="settings must be ExpertSettings or None, got dict"):
        ScriptedExpert("cartesian", settings={"approach_height": 0.05})
    with pytest.raises(TypeError, match="spec must be ArmSpec or None, got str"):
        ScriptedExpert("cartesian", spec="long")
    with pytest.raises(TypeError, match="feeder must be FeederConfig or None, got tuple"):
        ScriptedExpert("cartesian", feeder=(0.0, 0.3))


def test_settings_steer_the_expert():
    env = gym.make(ENV_ID, start_layers=0)
    try:
        obs, _ = env.reset(seed=2)
        tool_z = obs_field(obs["observation"], "tool_position")[2]
        block_top = obs_field(obs["observation"], "block_position")[2] + 0.0075
        # From above, the first steps head for the approach point: higher approach, less descent.
        low = ScriptedExpert(settings=ExpertSettings(approach_height=0.02)).predict(obs)[0]
        high = ScriptedExpert(settings=ExpertSettings(approach_height=0.2)).predict(obs)[0]
        assert tool_z > block_top + 0.2
        assert low[2] < high[2] and np.array_equal(low[-1:], high[-1:])
        np.testing.assert_array_equal(ScriptedExpert(settings=ExpertSettings()).predict(obs)[0],
                                      ScriptedExpert().predict(obs)[0])
    finally:
        env.close()


def _descending(env, phase: str, seed: int = 4) -> np.ndarray:
    """The first observation on the default expert's way down in ``phase`` ("pick" or "place"), past the
    height where the descent counts as under way and at least 5 mm above its end."""
    s, h = ExpertSettings(), 0.015
    expert = ScriptedExpert.for_env(env)
    obs, _ = env.reset(seed=seed)
    for _ in range(400):
        action = expert.predict(obs)[0]
        o = obs["observation"]
        tool_z = obs_field(o, "tool_position")[2]
        if phase == "pick":
            end = obs_field(o, "block_position")[2] + h / 2
            under_way = end + s.approach_height - s.descent_depth
        else:
            end = obs_field(o, "slot_position")[2] + h / 2
            under_way = end + h + s.carry_clearance - s.descent_depth
        if expert.phase.value == phase and end + 0.005 < tool_z < under_way - 0.002:
            return o.copy()
        obs, _, terminated, truncated, _ = env.step(action)
        assert not (terminated or truncated)
    raise AssertionError(f"the expert never went down in phase {phase}")


@pytest.mark.parametrize("phase, field", [("pick", "block_position"), ("place", "slot_position")])
def test_graded_descent_slows_down_off_line_where_the_gated_one_rises(phase, field):
    env = gym.make(ENV_ID, start_layers=0)
    try:
        o = _descending(env, phase)
    finally:
        env.close()
    gated, graded = ScriptedExpert(), ScriptedExpert(settings=ExpertSettings(descent="graded"))
    lined_up = ScriptedExpert(settings=ExpertSettings(descent="graded")).predict(o)[0]
    assert lined_up[2] < 0.0
    # Where the tool must go in x-y, less where it is: the block (pick), or about the slot less the block (place).
    error = obs_field(o, "block_position")[:2] - obs_field(o, "tool_position")[:2]
    if phase == "place":
        error = obs_field(o, "slot_position")[:2] - obs_field(o, "block_position")[:2]

    def off_by(distance: float) -> np.ndarray:
        """``o`` with ``field`` moved so that the tool is ``distance`` (m) off it in +x."""
        shifted = o.copy()
        shifted[..., OBSERVATION_SLICES[field]] += np.array([distance - error[0], -error[1], 0.0])
        return shifted

    down = []
    for off in (0.0085, 0.009, 0.0095, 0.0098):  # past the descending alignment, inside off_target_xy (10 mm)
        shifted = off_by(off)
        assert gated.predict(shifted)[0][2] > 0.0  # back up to line up again
        action = graded.predict(shifted)[0]
        assert graded.phase.value == phase and action[0] > 0.0  # on the way down, lining up in x
        down.append(-action[2])
    # Slower the farther off (down to the end of the descent, the step can be short of the graded one).
    assert 0.0 < down[-1] < down[0] and all(a >= b for a, b in zip([-lined_up[2], *down], down, strict=False))
    assert graded.predict(off_by(0.0105))[0][2] >= 0.0  # off target: as gated


def test_expert_drives_an_sb3_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda k=k: gym.make(ENV_ID, start_layers=k) for k in (1, 12)])
    expert = ScriptedExpert.for_env(venv)
    try:
        venv.seed(3)
        obs = venv.reset()
        done_success = {}
        for _ in range(250):
            actions, _ = expert.predict(obs)
            assert actions.shape == (2, 5)
            obs, rewards, dones, infos = venv.step(actions)
            for i, (done, info) in enumerate(zip(dones, infos, strict=True)):
                if done and i not in done_success:
                    done_success[i] = info["is_success"]
            if len(done_success) == 2:
                break
        assert done_success == {0: True, 1: True}
    finally:
        venv.close()


# --------------------------------------------------------------------------- placing blocks


@pytest.mark.parametrize(
    "mode, layers",
    [("cartesian", (0, 4, 7, 10, 14, 17)), ("joint", (1, 3, 8, 11, 15, 17))],
)
def test_expert_places_a_block_on_every_layer(mode, layers):
    env = gym.make(ENV_ID, action_mode=mode)
    expert = ScriptedExpert(mode)
    try:
        for k, start_layers in enumerate(layers):
            steps, info, terminated, truncated = run_episode(env, expert, seed=100 + k, start_layers=start_layers)
            where = f"{mode} start_layers={start_layers}"
            assert info["start_layers"] == start_layers, where
            assert terminated and not truncated, where
            assert info["is_success"] and info["blocks_placed"] == 1, where
            assert steps < 160, where  # ~80-115 steps measured; 200 is the limit
            (errors,) = info["placement_errors"]
            assert errors["xy"] < CRITERIA.xy_tolerance, where
            assert abs(errors["z"]) < CRITERIA.z_tolerance, where
            assert errors["yaw"] < CRITERIA.yaw_tolerance, where
            # The expert is far better than the tolerances.
            assert errors["xy"] < 0.002 and abs(errors["z"]) < 0.002, (where, errors)
            assert errors["yaw"] < math.radians(1), (where, errors)
            assert info["disturbance"] < 0.002 and not info["collapsed"], where
    finally:
        env.close()


def test_expert_via_make_start_layers_and_max_jitter():
    env = gym.make(ENV_ID, start_layers=13, feeder_jitter_xy=0.03, feeder_jitter_yaw=math.radians(45))
    expert = ScriptedExpert.for_env(env)
    try:
        for seed in range(3):
            steps, info, terminated, _ = run_episode(env, expert, seed=seed)
            assert terminated and info["is_success"] and info["start_layers"] == 13, seed
    finally:
        env.close()


def test_expert_builds_three_blocks_in_a_row():
    env = gym.make(ENV_ID, blocks_per_episode=3, start_layers=5, action_mode="joint")
    expert = ScriptedExpert("joint")
    try:
        steps, info, terminated, truncated = run_episode(env, expert, seed=0)
        assert terminated and not truncated and info["is_success"]
        assert info["blocks_placed"] == 3 and len(info["placement_errors"]) == 3
        assert all(e["xy"] < CRITERIA.xy_tolerance and e["yaw"] < CRITERIA.yaw_tolerance
                   for e in info["placement_errors"])
    finally:
        env.close()


@pytest.mark.parametrize("mode", ["cartesian", "joint"])
def test_expert_finishes_the_tower_over_the_top_layers(mode):
    # After the last block of layer 17 the clearance height is out of the arm's reach over the tower; the
    # joint-mode expert used to stop there (block 52) in every whole build.
    env = gym.make(ENV_ID, blocks_per_episode=6, start_layers=16, action_mode=mode)
    try:
        steps, info, terminated, truncated = run_episode(env, ScriptedExpert.for_env(env), seed=0)
        assert terminated and not truncated and info["blocks_placed"] == 6, (mode, steps, info["blocks_placed"])
        assert info["is_success"] and info["tower_stood"], mode
        assert steps < 6 * 150, (mode, steps)  # ~110 per block measured; 200 is the limit
    finally:
        env.close()


@pytest.mark.parametrize("mode, seed, layers, release_at",
                         [("cartesian", 0, 2, 3), ("joint", 1, 9, 10), ("cartesian", 2, 16, 20)])
def test_expert_recovers_from_a_dropped_block(mode, seed, layers, release_at):
    env = gym.make(ENV_ID, action_mode=mode)
    expert = ScriptedExpert(mode)
    try:
        steps, info, terminated, truncated = run_episode(env, expert, seed, layers, force_release_at=release_at)
        assert terminated and info["is_success"], info
    finally:
        env.close()


def test_expert_recovers_from_a_block_dropped_into_its_slot_turned():
    env = gym.make(ENV_ID, action_mode="joint")
    expert = ScriptedExpert("joint")
    try:
        steps, info, terminated, truncated = run_episode(env, expert, seed=0, start_layers=2, force_release_at=40)
        assert info["block_xy_error"] < 0.005 or info["is_success"]  # it did land in (or near) its slot
        assert terminated and info["is_success"], {k: info[k] for k in ("block_xy_error", "block_yaw_error")}
    finally:
        env.close()


NEXT_TO_TOWER = """
import gymnasium as gym
import jenga_gym
from agents.scripted import ScriptedExpert
from jenga_gym.envs.jenga_tower import obs_field
from jenga_gym.envs.observation import OBSERVATION_SLICES
env = gym.make("JengaTower-v0", action_mode="cartesian")
expert = ScriptedExpert("cartesian")
obs, info = env.reset(seed=1, options={"start_layers": 9})
held = 0
for t in range(200):
    action, _ = expert.predict(obs)
    if obs_field(obs["observation"], "suction_on_held")[1] > 0.5:
        held += 1
        if held == 40:  # the vacuum fails mid-carry; the block lands on the table beside the tower
            action = action.copy()
            action[-1] = -1.0
    obs, reward, terminated, truncated, info = env.step(action)
    if terminated or truncated:
        break
frozen = env.unwrapped.task.block in env.unwrapped.scene.blocks.frozen
print("RESULT", info["is_success"], frozen, t + 1, flush=True)
"""


def test_expert_recovers_from_a_block_dropped_next_to_the_tower():
    import os
    import subprocess
    import sys

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    result = subprocess.run([sys.executable, "-c", NEXT_TO_TOWER], capture_output=True, text=True, timeout=120,
                            cwd=root)
    assert result.returncode == 0, f"crashed with return code {result.returncode}"
    assert "RESULT True False" in result.stdout, result.stdout


# --------------------------------------------------------------------------- command line


def test_cli_records_the_expert(tmp_path, capsys):
    from PIL import Image

    gif, png = tmp_path / "out" / "expert.gif", tmp_path / "last.png"
    code = main(["--output", str(gif), "--env-kwargs", "start_layers:17", "blocks_per_episode:1",
                 "--frame-every", "20", "--size", "32", "--final-frame", str(png)])
    assert code == 0
    out = capsys.readouterr().out
    assert "placed 1/1 blocks" in out and "success True" in out and f"wrote {gif}" in out
    with Image.open(gif) as image:
        assert image.size == (32, 32)
    with Image.open(png) as image:
        assert image.format == "PNG"


def test_cli_aliases_set_the_env_kwargs(tmp_path, capsys):
    gif = tmp_path / "e.gif"
    # --video is --output's other name; --blocks/--start-layers/--action-mode set env kwargs.
    code = main(["--video", str(gif), "--blocks", "1", "--start-layers", "17", "--action-mode", "joint",
                 "--frame-every", "50", "--size", "16"])
    assert code == 0 and gif.exists()
    captured = capsys.readouterr()
    assert "placed 1/1 blocks" in captured.out
    # ceil(steps / 50) frames plus the last one: far fewer than the default stride's
    steps = int(captured.out.split(" steps")[0].rsplit(" ", 1)[1])
    assert f"({-(-steps // 50) + 1} frames)" in captured.out


@pytest.mark.parametrize("argv, message", [
    (["--output", "x.avi"], "--output: video path must end in .gif or .mp4"),
    (["--blocks", "2", "--env-kwargs", "blocks_per_episode:3"], "--blocks 2 contradicts --env-kwargs"),
    (["--blocks", "60"], r"blocks_per_episode must be an int in \[1, 54\]"),
    (["--start-layers", "18"], r"start_layers must be 'random' or an int in \[0, 17\]"),
    (["--env-kwargs", "no_such_argument:1"], "no_such_argument"),
    (["--frame-every", "0"], "--frame-every and --fps must be >= 1"),
    (["--env-kwargs", "oops"], "key:value"),
])
def test_cli_bad_arguments_exit_with_usage_errors(tmp_path, capsys, argv, message):
    with pytest.raises(SystemExit) as exit_info:
        main(["--output", str(tmp_path / "e.gif"), *argv] if argv[0] != "--output" else argv)
    assert exit_info.value.code == 2
    assert re.search(message, capsys.readouterr().err)
    assert not (tmp_path / "e.gif").exists()


def test_the_every_alias_is_gone(capsys):
    with pytest.raises(SystemExit) as exit_bad:
        main(["--every", "5"])
    assert exit_bad.value.code == 2 and "--every" in capsys.readouterr().err


def test_the_expert_names_its_phase():
    from agents.scripted import Phase

    env = gym.make(ENV_ID, start_layers=0)
    try:
        expert = ScriptedExpert.for_env(env)
        assert expert.phase is None
        obs, _ = env.reset(seed=0)
        seen = []
        for _ in range(200):
            action, _ = expert.predict(obs)
            if not seen or seen[-1] != expert.phase:
                seen.append(expert.phase)
            obs, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                break
        assert terminated
        # A clean pick and place goes through these phases in this order.
        order = [Phase.APPROACH, Phase.PICK, Phase.LIFT, Phase.CARRY, Phase.PLACE, Phase.RELEASE]
        assert [p for p in seen if p in order][:1] == [Phase.APPROACH]
        assert all(p in seen for p in order), seen
        batch = {k: np.stack([v, v]) for k, v in obs.items()}
        expert.predict(batch)
        assert len(expert.phases) == 2
    finally:
        env.close()
