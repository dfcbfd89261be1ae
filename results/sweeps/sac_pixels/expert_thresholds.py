"""The scripted expert with the pixel demonstrations' settings against the default, noise-free, on the same 60
single blocks (seeds 20 000-20 059): placements and median steps of each.

usage: python expert_thresholds.py
"""

import math

import gymnasium as gym
import numpy as np

import jenga_gym  # noqa: F401  (registers the env)
from agents.scripted import ExpertSettings, ScriptedExpert

SETTINGS = {
    "default": {},
    "continuous grasp, pick_yaw 8 deg": {"grasp": "continuous", "pick_yaw": math.radians(8)},
    "and place_yaw 6 deg, place_xy 6 mm": {"grasp": "continuous", "pick_yaw": math.radians(8),
                                           "place_yaw": math.radians(6), "place_xy": 0.006},
}


def main(episodes: int = 60) -> None:
    env = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers="random")
    for name, settings in SETTINGS.items():
        placed, steps = 0, []
        for seed in range(20_000, 20_000 + episodes):
            obs, _ = env.reset(seed=seed)
            expert = ScriptedExpert.for_env(env, ExpertSettings(**settings))
            done, n = False, 0
            while not done:
                obs, _, terminated, truncated, info = env.step(expert.predict(obs)[0])
                done, n = terminated or truncated, n + 1
            placed += bool(info["is_success"])
            steps.append(n)
        print(f"{name}: {placed}/{episodes} placed, median {np.median(steps):.0f} steps")


if __name__ == "__main__":
    main()
