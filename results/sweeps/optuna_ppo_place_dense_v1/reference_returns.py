"""The Optuna objective's scale: the mean return, on the dense reward of JengaPlaceDense-v1, of the scripted
expert, of a policy that holds the block still (every action 0, the cup on), and of uniform random actions,
over 10 episodes (as many as each evaluation of the search) on seeds 10 000-10 009. Writes ``reference_returns.yml``.

Run from the checkout: ``python results/sweeps/optuna_ppo_place_dense_v1/reference_returns.py``.
"""

from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

import jenga_gym  # noqa: F401  (registers the ids)
from agents.scripted import ScriptedExpert

HERE = Path(__file__).resolve().parent
ENV_ID, EPISODES, SEED = "JengaPlaceDense-v1", 10, 10_000


def returns(policy: str) -> dict:
    """Mean, min and max return, success rate and mean length of ``policy`` over the episodes."""
    env = gym.make(ENV_ID)
    env.action_space.seed(SEED)
    expert = ScriptedExpert.for_env(env)
    hold = np.zeros(env.action_space.shape, dtype=np.float32)
    hold[-1] = 1.0  # the cup's command on: the block stays held
    totals, successes, lengths = [], [], []
    for episode in range(EPISODES):
        obs, _ = env.reset(seed=SEED + episode)
        total, steps, done, info = 0.0, 0, False, {}
        while not done:
            if policy == "expert":
                action = expert.predict(obs)[0]
            elif policy == "hold":
                action = hold
            else:
                action = env.action_space.sample()
            obs, reward, terminated, truncated, info = env.step(action)
            total, steps, done = total + float(reward), steps + 1, terminated or truncated
        totals.append(total)
        successes.append(bool(info["is_success"]))
        lengths.append(steps)
    env.close()
    return {"mean_return": round(float(np.mean(totals)), 2), "min_return": round(min(totals), 2),
            "max_return": round(max(totals), 2), "success": float(np.mean(successes)),
            "mean_length": float(np.mean(lengths))}


if __name__ == "__main__":
    table = {policy: returns(policy) for policy in ("expert", "hold", "random")}
    (HERE / "reference_returns.yml").write_text(yaml.safe_dump(table, sort_keys=False))
    print(yaml.safe_dump(table, sort_keys=False))
