"""agents.shaping: the steps to go are a lower bound on the expert's, the shaping telescopes, a failure costs
what never finishing does, bad input is refused."""

import gymnasium as gym
import numpy as np
import pytest

import jenga_gym  # noqa: F401
from agents.scripted import ScriptedExpert
from agents.shaping import FailurePenalty, PaceShaping, steps_to_go


def _expert_episode(gamma: float, blocks: int, layer: int, seed: int):
    env = PaceShaping(gym.make("JengaTower-v0", blocks_per_episode=blocks, start_layers="random"), gamma)
    expert = ScriptedExpert.for_env(env.unwrapped)
    obs, info = env.reset(seed=seed, options={"start_layers": layer})
    rows = [(steps_to_go(obs["observation"]), info["blocks_placed"], None, None)]
    first_potential = env.potential(obs["observation"], info, block_done=False)
    while True:
        obs, reward, terminated, truncated, info = env.step(expert.predict(obs)[0])
        rows.append((steps_to_go(obs["observation"]), info["blocks_placed"], reward, info["env_reward"]))
        if terminated or truncated:
            return rows, info, first_potential


def test_the_steps_to_go_never_exceed_the_experts_and_fall_as_it_works():
    rows, info, _ = _expert_episode(0.99, blocks=2, layer=9, seed=4)
    assert info["is_success"]
    placed = np.array([r[1] for r in rows])
    bound = np.array([r[0] for r in rows])
    for block in range(2):
        steps = np.flatnonzero(placed == block)  # observations of this block before it is placed
        if block > 0:
            steps = steps[1:]  # the step that placed the block before still shows that block
        actual = steps[-1] + 1 - steps  # steps the expert still took from each of them
        assert np.all(bound[steps] <= actual + 1.0)  # the release may come a step earlier than it counts
        assert bound[steps[0]] > 30.0 > bound[steps[-1]]  # a whole cycle at the start, nearly none at the end


def test_the_shaped_return_is_the_envs_minus_the_first_potential():
    gamma = 0.99
    rows, info, first_potential = _expert_episode(gamma, blocks=1, layer=2, seed=8)
    assert info["is_success"]
    shaped = np.array([r[2] for r in rows[1:]])
    sparse = np.array([r[3] for r in rows[1:]])
    discounts = gamma ** np.arange(len(shaped))
    # potential-based shaping telescopes: sum g^t (r + g P' - P) = sum g^t r - P(s0), with P = 0 at the end
    assert np.dot(discounts, shaped) == pytest.approx(np.dot(discounts, sparse) - first_potential, abs=1e-6)
    assert first_potential < -30.0


class _Falls(gym.Env):
    """Ends at its first step without success, as a collapse does."""

    observation_space = gym.make("JengaTower-v0").observation_space
    action_space = gym.spaces.Box(-1.0, 1.0, shape=(5,))

    def reset(self, seed=None, options=None):
        self._env = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=0)
        obs, info = self._env.reset(seed=0)
        return obs, info

    def step(self, action):
        obs, reward, _, truncated, info = self._env.step(np.zeros(5))
        return obs, reward, True, truncated, {**info, "is_success": False}


def test_a_failed_ending_costs_what_never_finishing_does():
    gamma = 0.9
    env = PaceShaping(_Falls(), gamma)
    obs, info = env.reset()
    potential = env.potential(obs["observation"], info, block_done=False)
    _, reward, terminated, _, info = env.step(np.zeros(5))
    assert terminated
    assert reward == pytest.approx(info["env_reward"] - potential - gamma / (1 - gamma))


@pytest.mark.parametrize("kw", [dict(gamma=1.0), dict(gamma=float("nan")), dict(gamma=0.9, cycle_steps=-1)])
def test_bad_settings_are_refused(kw):
    with pytest.raises(ValueError, match="gamma|cycle_steps"):
        PaceShaping(gym.make("JengaTower-v0"), **kw)


def test_the_failure_penalty_charges_only_an_episode_that_ends_unplaced():
    short = FailurePenalty(gym.make("JengaTower-v0", steps_per_block=5, reward_type="sparse"), 200.0)
    short.reset(seed=0)
    rewards = [short.step(np.zeros(5, dtype=np.float32))[1] for _ in range(5)]  # standing still: the time limit
    assert rewards == [-1.0] * 4 + [-201.0]
    placing = FailurePenalty(gym.make("JengaTower-v0", reward_type="sparse", start_layers=2), 200.0)
    expert = ScriptedExpert.for_env(placing.unwrapped)
    obs, _ = placing.reset(seed=1)
    while True:
        obs, reward, terminated, truncated, info = placing.step(expert.predict(obs)[0])
        if terminated or truncated:
            break
    assert info["is_success"] and reward > -2.0  # a placement is not charged
    with pytest.raises(ValueError, match="failure penalty must be a number >= 0, got -1"):
        FailurePenalty(placing, -1)
