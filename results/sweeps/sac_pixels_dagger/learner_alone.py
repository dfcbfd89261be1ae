"""Per DAgger round of a run: the episodes its policy placed on its own (a placement within the first 150 steps,
before the expert's takeover could act), read from the round's dataset in the run folder.

usage: python learner_alone.py logs/sweeps/sac_pixels_dagger/sac/JengaTower-v0_1 [more run folders]
"""
import sys
from pathlib import Path

import h5py
import numpy as np

TAKEOVER = 150
for run in sys.argv[1:]:
    row = []
    for r in range(4):
        with h5py.File(Path(run) / "dagger" / f"round_{r}" / "data" / "main_data.hdf5", "r") as f:
            alone = 0
            for name in f:
                placed = np.asarray(f[name]["infos"]["blocks_placed"])
                first = np.flatnonzero(placed > 0)
                alone += bool(first.size) and first[0] <= TAKEOVER
            row.append(f"{alone}/{len(f)}")
    print(run, "learner alone per round:", ", ".join(row))
