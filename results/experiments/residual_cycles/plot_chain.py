"""The chained evaluation along training (blocks placed in 18 whole layers, and the steps per block in the layers
completed), per seed: the residual trained on single blocks from home (`../../sweeps/ppo_residual_away`) beside the
ones trained on cycles of a build (this folder: `sweeps/cycles`, and `sweeps/cycles_clear` with the gate
`speed_clear_of_tower`).

Run from the checkout: ``python results/experiments/residual_cycles/plot_chain.py``.
"""

import importlib.util
from pathlib import Path

import yaml
from matplotlib.figure import Figure

HERE = Path(__file__).resolve().parent
AWAY = HERE.parents[1] / "sweeps" / "ppo_residual_away"
_spec = importlib.util.spec_from_file_location("plot_away", AWAY / "plot_chain.py")
_away = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_away)
chain_curve = _away.chain_curve  # one reading of evaluations_chain.npz for both figures

RUNS = {"single blocks from home (ppo_residual_away)": sorted((AWAY / "ppo").glob("JengaTower-v0_*")),
        "cycles of a build (ppo_residual_cycles)": sorted((HERE / "sweeps" / "cycles" / "ppo").glob("JengaTower-v0_*")),
        "cycles, gate speed_clear_of_tower": sorted((HERE / "sweeps" / "cycles_clear" / "ppo").glob("JengaTower-v0_*"))}


def main() -> None:
    fig = Figure(figsize=(11, 4.2))
    placed_ax, pace_ax = fig.subplots(1, 2)
    for k, (label, runs) in enumerate(RUNS.items()):
        for run in runs:
            steps, placed, pace = chain_curve(run)
            seed = yaml.safe_load((run / "config.yml").read_text())["seed"]
            style = dict(color=f"C{k}", marker="o", ms=3, lw=1.2, alpha=0.8,
                         label=label if seed == min(int(r.name[-1]) - 1 for r in runs) else None,
                         ls=("-", "--", ":")[seed])
            placed_ax.plot(steps, placed, **style)
            pace_ax.plot(steps, pace, **style)
    placed_ax.set(xlabel="training steps", ylabel="blocks placed in 18 whole layers", ylim=(0.5, 1.02),
                  title="chained evaluation: placements (seeds 0, 1, 2: -, --, :)")
    pace_ax.axhline(83.2, color="C3", lw=0.8, ls="--")
    pace_ax.text(0, 83.7, "aim: 25% fewer than the expert (83)", fontsize=7, color="C3")
    pace_ax.set(xlabel="training steps", ylabel="steps per block, complete layers", ylim=(80, 115),
                title="chained evaluation (3-block episodes from home): pace")
    placed_ax.legend(fontsize=7, loc="lower left")
    for ax in (placed_ax, pace_ax):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(HERE / "chain_curves.png", dpi=100)


if __name__ == "__main__":
    main()
