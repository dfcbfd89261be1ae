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
from jenga_gym.registration import TASKS, env_kwargs_of

# Episodes of the expert per task: >= 95% of them must succeed. The whole build is one episode of 54
# blocks (its 20-build figure is in results/whole_tower_20); a layer is three blocks in a row.
EXPERT_EPISODES = {"Place": 20, "PickAndPlace": 20, "Layer": 7, "Build": 1}
LADDER = [env_id for env_id in ENV_IDS if env_id != jenga_gym.ENV_ID]


def _task(env_id: str) -> str:
    name = env_id.removeprefix("Jenga").removesuffix("-v0").removesuffix("Dense").removesuffix("Joints")
    return "PickAndPlace" if name == "Tower" else name


def _sparse_twin(env_id: str) -> str:
    return env_id.replace("Dense-v0", "-v0")


def test_the_ladder_is_every_task_with_every_control_and_reward():
    assert ENV_IDS[0] == "JengaTower-v0" and len(ENV_IDS) == 1 + 4 * 2 * 2 == len(set(ENV_IDS))
    for task in TASKS:
        for suffix in ("", "Dense", "Joints", "JointsDense"):
            assert f"Jenga{task}{suffix}-v0" in ENV_IDS
    assert env_kwargs_of("JengaBuildJointsDense-v0") == {
        "blocks_per_episode": 54, "start_layers": 0, "start_held": 0.0, "action_mode": "joint",
        "reward_type": "dense"}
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
    env = gym.make("JengaLayer-v0", start_layers=4, action_mode="joint")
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


def _random_rollout(env_id: str, seed: int, steps: int = 25) -> list:
    env = gym.make(env_id)
    try:
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        out = [obs["observation"]]
        for _ in range(steps):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            out.append(np.append(obs["observation"], [reward, terminated, truncated]))
        return out
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_same_seed_gives_the_same_episode(env_id):
    a, b = _random_rollout(env_id, 7), _random_rollout(env_id, 7)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[1], _random_rollout(env_id, 8)[1])


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_scripted_expert_succeeds(env_id):
    if env_id.endswith("Dense-v0") or env_id == jenga_gym.ENV_ID:
        # The reward type never enters the dynamics, and JengaTower-v0 is JengaPickAndPlace-v0: the expert's
        # episode is its twin's, step for step (so the twin's success is its own); the rewards differ.
        twin = "JengaPickAndPlace-v0" if env_id == jenga_gym.ENV_ID else _sparse_twin(env_id)
        steps = [_expert_steps(name, seed=3, n=150) for name in (env_id, twin)]
        for (obs, _), (twin_obs, _) in zip(*steps, strict=True):
            np.testing.assert_array_equal(obs, twin_obs)
        rewards = [np.array([r for _, r in s]) for s in steps]
        assert env_id == jenga_gym.ENV_ID or not np.array_equal(*rewards)  # the dense reward is not the sparse
        return
    env = gym.make(env_id)
    try:
        expert = ScriptedExpert.for_env(env.unwrapped)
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
