"""Each run's closing evaluation split by start layer (episode i starts on layer i mod 18,
agents.rollout.episode_options).

usage: python by_layer.py   (from this folder)
"""

from pathlib import Path

import numpy as np

LAYERS = 18
for run in sorted(Path("sac").glob("JengaTower-v0_*")):
    successes = np.load(run / "evaluations.npz")["successes"][-1]
    placed = [f"{int(successes[layer::LAYERS].sum())}/{len(successes[layer::LAYERS])}" for layer in range(LAYERS)]
    print(run.name, " ".join(f"{layer}:{p}" for layer, p in enumerate(placed)))
