"""The PPO residuals' chained evaluation along training, per seed: blocks placed in the 18 whole layers, and
the steps per block in the layers completed. The gates side by side: `../ppo_residual` (`speed_off_tower`,
150 k steps), this folder (`speed_away_from_tower`, 300 k), and one seed each of `speed_clear_of_tower` and
`speed_above_tower` (300 k, `../../experiments/residual_sac/gate_*_seed0`).

Run from the checkout: ``python results/sweeps/ppo_residual_away/plot_chain.py``.
"""

from pathlib import Path

import numpy as np
import yaml
from matplotlib.figure import Figure

HERE = Path(__file__).resolve().parent
EXPERIMENTS = HERE.parents[1] / "experiments" / "residual_sac"
RUNS = {"gate speed_off_tower (ppo_residual)": sorted((HERE.parent / "ppo_residual" / "ppo").glob("JengaTower-v0_*")),
        "gate speed_away_from_tower (ppo_residual_away)": sorted((HERE / "ppo").glob("JengaTower-v0_*")),
        "gate speed_clear_of_tower (one seed)": [EXPERIMENTS / "gate_clear_seed0"],
        "gate speed_above_tower (one seed)": [EXPERIMENTS / "gate_above_seed0"]}


def chain_curve(run: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(timesteps, share of blocks placed, steps per block in the complete episodes) of a run."""
    with np.load(run / "evaluations_chain.npz") as data:
        steps, complete, blocks, episode_steps = (data[k] for k in ("timesteps", "successes", "blocks",
                                                                     "episode_steps"))
    done = complete > 0.5
    blocks_per_episode = blocks.shape[1] // complete.shape[1]
    pace = (episode_steps * done).sum(axis=1) / np.maximum(blocks_per_episode * done.sum(axis=1), 1)
    return steps, blocks.mean(axis=1), pace


def plot_chain_curves(runs: dict[str, list[Path]], out: Path) -> None:
    """Each labelled group of runs in its colour, seeds 0, 1, 2 as solid, dashed and dotted lines, into ``out``."""
    fig = Figure(figsize=(11, 4.2))
    placed_ax, pace_ax = fig.subplots(1, 2)
    for k, (label, group) in enumerate(runs.items()):
        for i, run in enumerate(group):
            steps, placed, pace = chain_curve(run)
            seed = yaml.safe_load((run / "config.yml").read_text())["seed"]
            style = dict(color=f"C{k}", marker="o", ms=3, lw=1.2, alpha=0.8,
                         label=label if i == 0 else None, ls=("-", "--", ":")[seed])
            placed_ax.plot(steps, placed, **style)
            pace_ax.plot(steps, pace, **style)
    placed_ax.axhline(0.9, color="grey", lw=0.8, ls="--")
    placed_ax.text(0, 0.905, "10 points below the clone", fontsize=7, color="grey")
    placed_ax.set(xlabel="training steps", ylabel="blocks placed in 18 whole layers", ylim=(0.5, 1.02),
                  title="chained evaluation: placements (seeds 0, 1, 2: -, --, :)")
    pace_ax.axhline(110.9, color="k", lw=0.8, ls="--")
    pace_ax.text(0, 111.4, "the expert, whole builds (110.9)", fontsize=7)
    pace_ax.axhline(83.2, color="C3", lw=0.8, ls="--")
    pace_ax.text(0, 83.7, "aim: 25% fewer (83)", fontsize=7, color="C3")
    pace_ax.set(xlabel="training steps", ylabel="steps per block, complete layers", ylim=(80, 115),
                title="chained evaluation (3-block episodes from home): pace")
    placed_ax.legend(fontsize=7, loc="lower left")
    for ax in (placed_ax, pace_ax):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def main() -> None:
    plot_chain_curves(RUNS, HERE / "chain_curves.png")


if __name__ == "__main__":
    main()
