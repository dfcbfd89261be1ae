"""The Optuna search's trials: each one's last evaluation (the objective, a mean return), the best so far, and
the returns of reference policies (``reference_returns.yml``) on the same axis. Writes ``study.png``.

Run from the checkout: ``python results/sweeps/optuna_ppo_place_dense_v1/plot_study.py``.
"""

from pathlib import Path

import numpy as np
import optuna
import yaml
from matplotlib.figure import Figure
from optuna.storages.journal import JournalFileBackend, JournalStorage

HERE = Path(__file__).resolve().parent
STUDY = "ppo_place_dense_v1"


def main() -> None:
    storage = JournalStorage(JournalFileBackend(str(HERE / "study.log")))
    trials = optuna.load_study(study_name=STUDY, storage=storage).trials
    references = yaml.safe_load((HERE / "reference_returns.yml").read_text())
    fig = Figure(figsize=(9, 4), tight_layout=True)
    ax = fig.add_subplot()
    for state, marker, label in ((optuna.trial.TrialState.COMPLETE, "o", "trial (last evaluation)"),
                                 (optuna.trial.TrialState.PRUNED, "x", "pruned (its last evaluation)")):
        picked = [t for t in trials if t.state == state]
        values = [t.value if t.value is not None else t.intermediate_values[max(t.intermediate_values)]
                  for t in picked]
        ax.plot([t.number for t in picked], values, marker, label=label)
    complete = [t.value if t.state == optuna.trial.TrialState.COMPLETE else -np.inf for t in trials]
    ax.step(range(len(trials)), np.maximum.accumulate(complete), where="post", color="k", lw=1, label="best so far")
    for name, colour in (("expert", "tab:green"), ("hold", "tab:orange"), ("random", "tab:red")):
        ax.axhline(references[name]["mean_return"], color=colour, ls="--", lw=1,
                   label=f"{name}: {references[name]['mean_return']:.1f}")
    ax.set_yscale("symlog", linthresh=10)
    ax.set_xlabel("trial")
    ax.set_ylabel("mean evaluation return (symlog)")
    ax.set_title("rl-zoo Optuna search, PPO on JengaPlaceDense-v1: 10 trials x 40 000 steps")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.savefig(HERE / "study.png", dpi=120)


if __name__ == "__main__":
    main()
