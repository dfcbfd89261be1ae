"""Whole builds by the mean action of several clones (a diagnostic, not a shipped agent).

python run.py OUT.json MODEL.zip [MODEL.zip ...]: 20 whole builds (54 blocks from layer 0, joint mode) on the
chained evaluation's seeds of training seed 0 (10 000 + 2 000 + k, as agents.callbacks draws them), each step's
action the mean of the models' deterministic actions (lean predict).
"""
import json
import sys
import time

import gymnasium as gym
import numpy as np

import jenga_gym  # noqa: F401
from agents.callbacks import EVAL_SEED_OFFSET, TOWER_KWARGS, TOWER_SEED_OFFSET
from agents.inference import lean
from agents.policies import load_policy
from agents.rollout import run_episode


class Mean:
    def __init__(self, models):
        self.models = [lean(m) for m in models]

    def predict(self, obs, deterministic=True):
        return np.mean([m.predict(obs, deterministic=True)[0] for m in self.models], axis=0), None


out, paths = sys.argv[1], sys.argv[2:]
env = gym.make("JengaTower-v0", action_mode="joint", **TOWER_KWARGS)
policy = Mean([load_policy(p, env) for p in paths])
rows = []
start = time.perf_counter()
for k in range(20):
    r = run_episode(policy, env, EVAL_SEED_OFFSET + TOWER_SEED_OFFSET + k, None)
    rows.append({"seed": r.seed, "success": r.success, "placed": r.blocks_placed, "steps": r.steps,
                 "collapsed": r.collapsed})
    print(k, rows[-1], flush=True)
summary = {"models": paths, "builds": len(rows), "complete": sum(r["success"] for r in rows),
           "blocks": sum(r["placed"] for r in rows), "wall_s": round(time.perf_counter() - start, 1), "rows": rows}
json.dump(summary, open(out, "w"), indent=1)
print(summary["complete"], "/", summary["builds"], "complete;", summary["blocks"], "blocks")
