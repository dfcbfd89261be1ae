"""Where a camera policy's single-block episodes end: the step the block was first held, and the block's
offset from its slot (mm) at the end, on seeds 10 000+ (the runs' evaluation seeds).

usage: python end_states.py MODEL.zip EPISODES
"""

import sys

import gymnasium as gym
import numpy as np
import torch as th

import jenga_gym  # noqa: F401  (registers the env)
from agents.policies import load_model
from jenga_gym.envs.observation import obs_field

CAMERAS = [{"name": "scene", "width": 64, "height": 64}, {"name": "wrist", "width": 64, "height": 64}]


def main(path: str, episodes: int) -> None:
    th.set_num_threads(1)
    model = load_model(path)
    env = gym.make("JengaTower-v0", obs_mode="rgbd", cameras=CAMERAS, blocks_per_episode=1, start_layers="random")
    for seed in range(episodes):
        obs, info = env.reset(seed=10_000 + seed)
        held_at, steps, done = None, 0, False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            steps, done = steps + 1, terminated or truncated
            if held_at is None and obs_field(obs["observation"], "suction_on_held")[1] > 0.5:
                held_at = steps
        offset = 1000 * (obs["achieved_goal"][:3] - obs["desired_goal"][:3])
        print(f"seed {10_000 + seed}: held at step {held_at}, {steps} steps, block - slot (mm) "
              f"{np.round(offset, 1)}, success {info.get('is_success')}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
