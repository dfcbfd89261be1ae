"""Replay one whole build of a policy and print, every 10 steps from the last placement on, the cup's place, the
slot, the suction, the base's action beside the executed one, the joints and how far each is from its goal.

usage (from the checkout): python results/experiments/residual_cycles/replay_stall.py MODEL.zip SEED
"""
import sys

import gymnasium as gym
import numpy as np

import jenga_gym  # noqa: F401
from agents.policies import load_policy
from jenga_gym.envs.observation import obs_field

model, seed = sys.argv[1], int(sys.argv[2])
env = gym.make("JengaTower-v0", blocks_per_episode=54, start_layers=0)
policy = load_policy(model, env)
obs, info = env.reset(seed=seed)
placed, last_place, t = 0, 0, 0
rows = []
while True:
    action, _ = policy.predict(obs, deterministic=True)
    base, _ = policy.base.predict(obs, deterministic=True)
    o = obs["observation"]
    rows.append((t, obs_field(o, "tool_position").copy(), obs_field(o, "slot_position").copy(),
                 obs_field(o, "suction_on_held").copy(), np.asarray(base).copy(), np.asarray(action).copy(),
                 obs_field(o, "joint_angles").copy(), obs_field(o, "joint_goal").copy()))
    obs, r, term, trunc, info = env.step(action)
    t += 1
    if info.get("blocks_placed", placed) > placed:
        placed, last_place = info["blocks_placed"], t
    if term or trunc or t > last_place + 400:
        break
print("placed", placed, "last placement at", last_place, "stopped at", t)
for row in rows[last_place - 5: last_place + 400: 10]:
    tt, tool, slot, held, base, act, q, qg = row
    print(f"{tt:5d} tool {np.round(tool, 3)} slot {np.round(slot, 3)} held {held} base {np.round(base, 2)} "
          f"act {np.round(act, 2)} q {np.round(q, 2)} dq {np.round(qg - q, 3)}")
