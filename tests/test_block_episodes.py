import gymnasium as gym
import numpy as np

import jenga_gym  # noqa: F401
from agents.block_episodes import BlockEpisodes
from agents.scripted import ScriptedExpert

KW = dict(blocks_per_episode=3, start_layers=4)


def _chain(env, expert, seed: int, resets: int):
    """Run the expert through ``resets`` learner episodes (the first reset seeded): their returns,
    lengths and observation vectors (the reset's first), and the last info."""
    returns, lengths, observations = [], [], []
    obs, _ = env.reset(seed=seed)
    for _ in range(resets):
        total, seen, done = 0.0, [obs["observation"]], False
        while not done:
            obs, reward, terminated, truncated, info = env.step(expert.predict(obs)[0])
            seen.append(obs["observation"])
            total, done = total + reward, terminated or truncated
        returns.append(total)
        lengths.append(len(seen) - 1)
        observations.append(seen)
        obs, _ = env.reset()
    return returns, lengths, observations, info


def test_each_block_is_its_own_episode_and_the_build_goes_on():
    plain = gym.make("JengaTower-v0", **KW)
    expert = ScriptedExpert.for_env(plain.unwrapped)
    whole_returns, whole_lengths, whole_obs, whole_info = _chain(plain, expert, seed=5, resets=1)
    assert whole_info["is_success"]

    env = BlockEpisodes(gym.make("JengaTower-v0", **KW))
    returns, lengths, observations, info = _chain(env, ScriptedExpert.for_env(env.unwrapped), seed=5, resets=3)
    assert info["is_success"] and not info["block_episode_end"]
    assert sum(lengths) == whole_lengths[0] and all(n > 20 for n in lengths)
    assert sum(returns) == whole_returns[0]
    # the same build: each carried reset returns the observation of the step that placed the block, and
    # the three learner episodes joined there are the env's episode
    for before, after in zip(observations[:-1], observations[1:], strict=True):
        np.testing.assert_array_equal(after[0], before[-1])
    chained = observations[0] + [o for seen in observations[1:] for o in seen[1:]]
    np.testing.assert_array_equal(np.array(chained), np.array(whole_obs[0]))


def test_a_seeded_reset_starts_a_new_build():
    env = BlockEpisodes(gym.make("JengaTower-v0", **KW))
    expert = ScriptedExpert.for_env(env.unwrapped)
    first, _ = env.reset(seed=9)
    obs, done = first, False
    while not done:
        obs, _, done, truncated, info = env.step(expert.predict(obs)[0])
        done = done or truncated
    assert info["block_episode_end"] and info["blocks_placed"] == 1
    again, info = env.reset(seed=9)
    assert info["blocks_placed"] == 0
    np.testing.assert_array_equal(again["observation"], first["observation"])
