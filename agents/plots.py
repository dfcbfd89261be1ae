"""The learning-curve figure of training runs: evaluation success rate against training steps.

Built on :class:`matplotlib.figure.Figure` directly (the Agg backend), so nothing needs a screen and
pyplot's global state is never touched. Callers import it when they draw, keeping matplotlib out of
their own import.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from agents.stats import wilson_interval

__all__ = ["plot_learning_curve"]


def plot_learning_curve(curves: dict[str, tuple[np.ndarray, np.ndarray]], expert_rate: float | None = None,
                        title: str = "JengaTower-v0, single-block placement") -> Figure:
    """Evaluation success rate against training steps, each point with its 95% Wilson interval
    (:func:`agents.stats.wilson_interval`, as the evaluation tables) as a band.

    :param curves: label -> (timesteps (n,), successes (n, episodes) of 0/1)
    :param expert_rate: the scripted expert's success rate, drawn as a reference line
    :param title: the axes' title
    :return: the figure
    """
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.add_subplot()
    for label, (steps, successes) in curves.items():
        successes = np.asarray(successes, dtype=float).reshape(len(steps), -1)
        trials = successes.shape[1]
        band = np.array([wilson_interval(int(round(k)), trials) for k in successes.sum(axis=1)]).reshape(-1, 2)
        ax.plot(steps, successes.mean(axis=1), marker="o", ms=3, label=label)
        ax.fill_between(steps, band[:, 0], band[:, 1], alpha=0.2)
    if expert_rate is not None:
        ax.axhline(expert_rate, color="k", ls="--", lw=1, label="scripted expert")
    ax.set_xlabel("training steps")
    ax.set_ylabel("success rate (eval episodes)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(loc="center right", fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    return fig
