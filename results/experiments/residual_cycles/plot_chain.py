"""The chained evaluation along training (blocks placed in 18 whole layers, and the steps per block in the layers
completed), per seed: the residual trained on single blocks from home (`../../sweeps/ppo_residual_away`) beside the
ones trained on cycles of a build (this folder: `sweeps/cycles`, `sweeps/cycles_clear` with the gate
`speed_clear_of_tower`, and `sweeps/cycles_clear_holding` with that gate and `turn: holding`).

Run from the checkout: ``python results/experiments/residual_cycles/plot_chain.py``.
"""

import importlib.util
from pathlib import Path

HERE = Path(__file__).resolve().parent
AWAY = HERE.parents[1] / "sweeps" / "ppo_residual_away"
_spec = importlib.util.spec_from_file_location("plot_away", AWAY / "plot_chain.py")
_away = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_away)  # one figure for both folders: that script's

RUNS = {"single blocks from home (ppo_residual_away)": sorted((AWAY / "ppo").glob("JengaTower-v0_*")),
        "cycles of a build (ppo_residual_cycles)": sorted((HERE / "sweeps" / "cycles" / "ppo").glob("JengaTower-v0_*")),
        "cycles, gate speed_clear_of_tower": sorted((HERE / "sweeps" / "cycles_clear" / "ppo").glob("JengaTower-v0_*")),
        "cycles, speed_clear_of_tower, turn: holding": sorted(
            (HERE / "sweeps" / "cycles_clear_holding" / "ppo").glob("JengaTower-v0_*"))}

if __name__ == "__main__":
    _away.plot_chain_curves(RUNS, HERE / "chain_curves.png")
