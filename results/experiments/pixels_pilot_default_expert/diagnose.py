"""Roll a camera policy (a model of hyperparams/sac_pixels.yml) out on single blocks, seen through the state.

Every 8th step it prints the expert's phase, the tool's height and heading, the policy's auxiliary estimate of
the block's heading (doubled, deg) beside the truth, and the policy's action beside the expert's (the expert
of the run's ``config.yml``, given as the third argument; else the default expert).

usage: python diagnose.py MODEL.zip EPISODES [RUN/config.yml]
"""

import math
import sys

import gymnasium as gym
import numpy as np
import torch as th
import yaml

import jenga_gym  # noqa: F401  (registers the env)
from agents.pixels import auxiliary_targets
from agents.policies import load_model
from agents.scripted import ExpertSettings, ScriptedExpert
from jenga_gym.envs.observation import PROPRIOCEPTION_SIZE, obs_field

CAMERAS = [{"name": "scene", "width": 64, "height": 64}, {"name": "wrist", "width": 64, "height": 64}]


def degrees(cos_sin) -> float:
    return round(math.degrees(math.atan2(cos_sin[1], cos_sin[0])), 1)


def main(path: str, episodes: int, settings: ExpertSettings | None = None) -> None:
    th.set_num_threads(1)
    model = load_model(path)
    model.policy.set_training_mode(False)
    extractor = model.policy.actor.features_extractor
    env = gym.make("JengaTower-v0", obs_mode="state+rgbd", cameras=CAMERAS, blocks_per_episode=1,
                   start_layers="random")
    for seed in range(episodes):
        obs, info = env.reset(seed=10_000 + seed)
        expert = ScriptedExpert.for_env(env, settings)
        for t in range(200):
            seen = {k: v for k, v in obs.items() if k in model.observation_space.spaces}
            seen["observation"] = obs["observation"][:PROPRIOCEPTION_SIZE]
            action, _ = model.predict(seen, deterministic=True)
            expert_action, _ = expert.predict(obs)
            estimate, truth = extractor.last_auxiliary[0].numpy(), auxiliary_targets(obs["observation"])
            state = obs["observation"]
            if t % 8 == 0:
                print(seed, t, expert.phase.value if expert.phase else None,
                      "tool z mm", round(1000 * obs_field(state, "tool_position")[2]),
                      "tool yaw", degrees(obs_field(state, "tool_yaw_cos_sin")),
                      "block yaw x2 estimate/true", degrees(estimate[8:10]), degrees(truth[8:10]),
                      "action", np.round(action, 2), "expert", np.round(expert_action, 2),
                      "held", obs_field(state, "suction_on_held")[1])
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        print("episode", seed, "success", info.get("is_success"))


if __name__ == "__main__":
    config = yaml.safe_load(open(sys.argv[3])) if len(sys.argv) > 3 else {}
    main(sys.argv[1], int(sys.argv[2]), ExpertSettings.from_yaml(config.get("hyperparams", {}).get("expert")))
