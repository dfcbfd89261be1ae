"""Where a whole build's steps go: the steps per placed block in each of the scripted expert's phases, over
the tower or away from it, for any policy (the expert only reads each observation to name its phase).

    python results/experiments/residual_sac/split_phases.py models/bc_sac_JengaTower-v0.zip 1000
"""

import sys
from collections import Counter

import gymnasium as gym

import jenga_gym  # noqa: F401
from agents.policies import load_policy
from agents.residual import _over_the_tower
from agents.scripted import ScriptedExpert


def split_phases(policy_path: str, seed: int) -> tuple[int, int, Counter]:
    """(blocks placed, steps, steps per (phase, "over"/"away")) of one whole build from the table."""
    env = gym.make("JengaTower-v0", blocks_per_episode=54, start_layers=0)
    policy = load_policy(policy_path, env.unwrapped)
    expert = ScriptedExpert.for_env(env.unwrapped)
    obs, info = env.reset(seed=seed)
    steps, counts = 0, Counter()
    terminated = truncated = False
    while not (terminated or truncated):
        action, _ = policy.predict(obs, deterministic=True)
        expert.predict(obs)
        phase = expert.phase.value if expert.phase is not None else "none"
        counts[phase, "over" if _over_the_tower(obs) else "away"] += 1
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
    return info["blocks_placed"], steps, counts


if __name__ == "__main__":
    placed, steps, counts = split_phases(sys.argv[1], int(sys.argv[2]))
    print(f"{placed} blocks placed in {steps} steps: {steps / max(placed, 1):.1f} per block")
    for (phase, where), n in sorted(counts.items()):
        print(f"  {phase:12s} {where:4s} {n / max(placed, 1):5.1f}")
