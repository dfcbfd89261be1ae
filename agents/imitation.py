"""DAgger: the learned policy drives, the scripted expert labels what it should have done.

Behaviour cloning alone learns the expert's states, not the ones its own small errors lead to
(a block 2 cm off the slot, a late release); the expert is stateless, so it labels any state
the learner reaches. Each iteration rolls out the current actor, adds the visited observations
with the expert's actions to the data set, and clones again (Ross et al., 2011).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from agents.demos import clone_actions
from agents.evaluate import episode_options
from agents.scripted import ScriptedExpert

__all__ = ["dagger"]


def dagger(model, env: gym.Env, observations: dict[str, np.ndarray], actions: np.ndarray, iterations: int = 5,
           episodes: int = 20, epochs: int = 20, seed: int = 0, env_kwargs: dict | None = None,
           log=print) -> list[float]:
    """Run DAgger on an off-policy SB3 model whose actor was cloned from ``(observations, actions)``.

    :param model: SAC, TD3, DDPG or TQC
    :param env: a single ``JengaTower-v0`` environment
    :param observations: the starting data set (dict of arrays), e.g. the demonstrations'
    :param actions: the expert's actions for them
    :param iterations: roll-out-and-clone rounds
    :param episodes: learner episodes per round
    :param epochs: cloning epochs per round over the whole aggregated data set
    :param seed: seeds of the roll-outs (``seed + 100000 * round + i``)
    :param env_kwargs: the environment's arguments (to spread start layers like the evaluation)
    :return: the learner's success rate in each round's roll-outs
    """
    expert = ScriptedExpert(env.unwrapped.action_mode)
    data_obs = {k: [np.asarray(v)] for k, v in observations.items()}
    data_act = [np.asarray(actions, dtype=np.float32)]
    rates = []
    for round_ in range(iterations):
        new_obs: dict[str, list] = {k: [] for k in data_obs}
        new_act, successes = [], 0
        for i in range(episodes):
            obs, _ = env.reset(seed=seed + 100_000 * (round_ + 1) + i,
                               options=episode_options(env, env_kwargs or {}, i))
            while True:
                label, _ = expert.predict(obs)
                for k in new_obs:
                    new_obs[k].append(obs[k])
                new_act.append(label)
                action, _ = model.predict(obs, deterministic=True)
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated:
                    successes += bool(info["is_success"])
                    break
        rates.append(successes / episodes)
        for k in data_obs:
            data_obs[k].append(np.asarray(new_obs[k]))
        data_act.append(np.asarray(new_act, dtype=np.float32))
        merged = {k: np.concatenate(v) for k, v in data_obs.items()}
        losses = clone_actions(model, merged, np.concatenate(data_act), epochs=epochs, seed=seed + round_)
        log(f"[dagger] round {round_ + 1}/{iterations}: learner success {rates[-1]:.0%} over {episodes} episodes, "
            f"{len(new_act)} states labelled, data {len(merged['observation'])}, loss {losses[-1]:.4f}")
    return rates
