"""Where the shipped pixel policy's failed episodes ended: the end state that jenga-evaluate records for each
episode with a block left unplaced (`unplaced` in results/single_block_pixels/results.json; offsets from the
slot, and whether the cup still holds the block). Run from the repository's root:

    python results/sweeps/sac_pixels_dagger/end_states.py
"""

import json
from pathlib import Path

results = json.loads(Path("results/single_block_pixels/results.json").read_text())
(episodes,) = results["episodes"].values()
for episode in episodes:
    end = episode["unplaced"]
    if end is not None:
        print(f"seed {episode['seed']}, layer {episode['start_layers']}: {episode['steps']} steps, held {end['held']}, "
              f"x-y {1000 * end['xy']:.1f} mm, z {1000 * end['z']:.1f} mm off the slot")
