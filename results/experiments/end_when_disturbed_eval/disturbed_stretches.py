"""Does a tower left disturbed come back? Count it in recorded datasets.

python disturbed_stretches.py K DATASET [DATASET ...]: in each dataset (agents.dataset format), every stretch of
at least K consecutive steps with info["disturbance"] above the success definition's 5 mm tolerance while the
same block is being handled, and how many of those stretches were followed by that block's placement.
"""
import sys

import numpy as np

from agents.dataset import load_demos
from jenga_gym.success import CRITERIA


def stretches(episode, least: int) -> tuple[int, int]:
    """(stretches of >= least disturbed steps, of which the block was placed afterwards) of one episode."""
    disturbed = np.asarray(episode.infos["disturbance"]) > CRITERIA.disturbance_tolerance
    placed = np.asarray(episode.infos["blocks_placed"])
    found = came_back = 0
    t = 0
    while t < len(disturbed):
        if not disturbed[t]:
            t += 1
            continue
        start = t
        while t < len(disturbed) and disturbed[t] and placed[t] == placed[start]:
            t += 1
        if t - start >= least:
            found += 1
            came_back += int(np.any(placed[t:] > placed[start]))
    return found, came_back


if __name__ == "__main__":
    least = int(sys.argv[1])
    for path in sys.argv[2:]:
        episodes = load_demos(path)
        counts = np.array([stretches(ep, least) for ep in episodes]).sum(axis=0)
        print(f"{path}: {len(episodes)} episodes; stretches disturbed >= {least} steps: {counts[0]}, "
              f"followed by a placement: {counts[1]}")
