"""The task ladder (jenga_gym.registration): every id makes, passes Gymnasium's checker, repeats its
episodes for a seed, and the scripted expert succeeds on it."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

import jenga_gym
from agents.rollout import episode_options, run_episode
from agents.scripted import ScriptedExpert
from jenga_gym import ENV_IDS
from jenga_gym.registration import LEGACY_ENV_IDS, TASKS, env_kwargs_of

# Episodes of the expert per task: >= 95% of them must succeed (all, at these counts; the 200-episode
# figures are in results/single_block_*). A layer is three blocks in a row. The whole build is one episode
# of 54 blocks, 17 s here: in cartesian mode the test builds it whole (20/20 in results/whole_tower_20); in
# joint mode it builds the first three layers of that episode (20/20 whole in results/whole_tower_joint_expert,
# and tests/test_expert.py checks the top layers), which keeps CI under ten minutes.
EXPERT_EPISODES = {"Place": 20, "PickAndPlace": 10, "Layer": 4, "Build": 1}
JOINT_BUILD_BLOCKS = 9
LADDER = [env_id for env_id in ENV_IDS if env_id != jenga_gym.ENV_ID]


def _task(env_id: str) -> str:
    name = env_id.removeprefix("Jenga").rsplit("-v", 1)[0].removesuffix("Dense").removesuffix("Joints")
    return "PickAndPlace" if name == "Tower" else name


def _sparse_twin(env_id: str) -> str:
    return env_id.rsplit("-v", 1)[0].removesuffix("Dense") + "-v1"


def test_the_ladder_is_every_task_with_every_control_and_reward():
    assert ENV_IDS[0] == "JengaTower-v0" and len(ENV_IDS) == 1 + 4 * 2 * 2 == len(set(ENV_IDS))
    for task in TASKS:
        for suffix in ("", "Joints"):
            assert f"Jenga{task}{suffix}-v1" in ENV_IDS and f"Jenga{task}{suffix}Dense-v1" in ENV_IDS
            assert {f"Jenga{task}{suffix}-v0", f"Jenga{task}{suffix}Dense-v0"} <= set(LEGACY_ENV_IDS)
    assert len(LEGACY_ENV_IDS) == 4 * 2 * 2 and not set(LEGACY_ENV_IDS) & set(ENV_IDS)
    assert env_kwargs_of("JengaPlace-v1") == {
        "blocks_per_episode": 1, "start_layers": "random", "start_held": 1.0, "action_mode": "cartesian",
        "reward_type": "sparse", "failure_penalty": 1.0}
    assert env_kwargs_of("JengaBuildJointsDense-v1") == {
        "blocks_per_episode": 54, "start_layers": 0, "start_held": 0.0, "action_mode": "joint",
        "reward_type": "dense", "failure_penalty": 1.0}
    assert env_kwargs_of("JengaBuildJointsDense-v0") == {  # the first version, kept for its results
        "blocks_per_episode": 54, "start_layers": 0, "start_held": 0.0, "action_mode": "joint",
        "reward_type": "dense"}
    for legacy in ("JengaPlaceDense-v0", "JengaPlace-v0"):
        assert gym.make(legacy).unwrapped.failure_penalty == 0.0
    with pytest.raises(ValueError, match="'JengaStack-v0' is not an id of jenga_gym; the ids are JengaTower-v0"):
        env_kwargs_of("JengaStack-v0")


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_every_id_makes_the_env_it_names(env_id):
    env = gym.make(env_id)
    try:
        unwrapped = env.unwrapped
        for key, value in env_kwargs_of(env_id).items():
            assert getattr(unwrapped, key) == value, key
        assert env.action_space.shape == ((6,) if unwrapped.action_mode == "joint" else (5,))
    finally:
        env.close()


def test_an_id_takes_the_environment_arguments_over_its_own():
    env = gym.make("JengaLayer-v1", start_layers=4, action_mode="joint")
    try:
        unwrapped = env.unwrapped
        assert (unwrapped.start_layers, unwrapped.action_mode, unwrapped.blocks_per_episode) == (4, "joint", 3)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gym.make(env_id)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            warnings.filterwarnings("ignore", message=".*infinity.*")  # unbounded Box observations are by design
            check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()


def _random_rollout(env: gym.Env, seed: int, steps: int = 15) -> list:
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    out = [obs["observation"]]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        out.append(np.append(obs["observation"], [reward, terminated, truncated]))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_same_seed_gives_the_same_episode(env_id):
    env, other = gym.make(env_id), gym.make(env_id)  # the second in another PyBullet world
    try:
        a, b = _random_rollout(env, 7), _random_rollout(other, 7)
        for x, y in zip(a, b, strict=True):
            np.testing.assert_array_equal(x, y)
        assert not np.array_equal(a[1], _random_rollout(env, 8)[1])
    finally:
        env.close()
        other.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_scripted_expert_succeeds(env_id):
    if "Dense-v" in env_id or env_id == jenga_gym.ENV_ID:
        # The reward type never enters the dynamics, and JengaTower-v0 is JengaPickAndPlace-v0: the expert's
        # episode is its twin's, step for step (so the twin's success is its own); the rewards differ.
        twin = "JengaPickAndPlace-v0" if env_id == jenga_gym.ENV_ID else _sparse_twin(env_id)
        steps = [_expert_steps(name, seed=3, n=80) for name in (env_id, twin)]
        for (obs, _), (twin_obs, _) in zip(*steps, strict=True):
            np.testing.assert_array_equal(obs, twin_obs)
        rewards = [np.array([r for _, r in s]) for s in steps]
        assert env_id == jenga_gym.ENV_ID or not np.array_equal(*rewards)  # the dense reward is not the sparse
        return
    env = gym.make(env_id)
    try:
        expert = ScriptedExpert.for_env(env.unwrapped)
        if env_id == "JengaBuildJoints-v1":
            obs, info = env.reset(seed=1000)
            while info["blocks_placed"] < JOINT_BUILD_BLOCKS:
                obs, _, terminated, truncated, info = env.step(expert.predict(obs)[0])
                assert not (terminated or truncated), f"{env_id}: ended after {info['blocks_placed']} blocks"
            return
        n = EXPERT_EPISODES[_task(env_id)]
        results = [run_episode(expert, env, 1000 + i, episode_options(env, env_kwargs_of(env_id), i)) for i in range(n)]
        success = sum(r.success for r in results) / n
        assert success >= 0.95, f"{env_id}: the expert succeeded in {success:.0%} of {n} episodes"
        if _task(env_id) == "Build":
            assert results[0].completes_tower and results[0].blocks_placed == 54
    finally:
        env.close()


def _expert_steps(env_id: str, seed: int, n: int) -> list:
    env = gym.make(env_id)
    try:
        expert = ScriptedExpert.for_env(env.unwrapped)
        obs, _ = env.reset(seed=seed)
        out = []
        for _ in range(n):
            obs, reward, terminated, truncated, _ = env.step(expert.predict(obs)[0])
            out.append((obs["observation"], reward))
            if terminated or truncated:
                break
        return out
    finally:
        env.close()
