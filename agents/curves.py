"""Learning curves of several training runs in one PNG, one run or several seeds per label.

``python -m agents.curves LABEL=RUN_DIR [LABEL=RUN_DIR ...] --output curve.png [--track tower]`` reads each
run's ``evaluations.npz`` (written by ``train.py``: success of the fixed-seed evaluation episodes every
``--eval-freq`` steps; with ``--track tower`` its whole builds, ``evaluations_tower.npz``, which the YAML's
``chain_eval`` adds, also after each DAgger round) and plots success rate against training steps, with the
scripted expert's rate as a reference line.

* ``LABEL=RUN_DIR``, one run: its curve, each evaluation with its 95% Wilson interval as a band
  (:func:`agents.stats.wilson_interval`, the interval of the evaluation tables too).
* ``LABEL=RUN1,RUN2,RUN3`` or ``LABEL='logs/sweep/sac/JengaTower-v0_*'`` (a glob, quoted so the shell leaves
  it alone; a sweep's set-aside ``*.abandoned-N`` folders are skipped), several seeds of one method: each
  seed's curve thin, their mean bold with a 95% stratified-bootstrap interval of that mean over the seeds as
  the band (:func:`agents.stats.seed_curve_band`, the band of the sweep summary).
"""

from __future__ import annotations

import argparse
import glob
import sys
from pathlib import Path

import numpy as np

from agents.io import atomic_write
from agents.runs import evaluations_file, read_evaluations
from agents.stats import DEFAULT_REPS, seed_curve_band
from jenga_gym.extras import exits_on_missing_extra

__all__ = ["load_curve", "expand_runs", "curves_figure", "main"]

_GLOB_CHARS = set("*?[")
# The periodic evaluation's tracks: single blocks, and chained ones (whole builds; chains of blocks).
TRACKS = ("single", "tower", "chain")
_TITLES = {"single": "JengaTower-v0, single-block placement", "tower": "JengaTower-v0, whole 54-block builds",
           "chain": "JengaTower-v0, chained blocks"}


def load_curve(run: str | Path, track: str = "single") -> tuple[np.ndarray, np.ndarray]:
    """(timesteps (n,), successes (n, episodes)) of a run folder (or its evaluation file).

    :param track: ``"single"`` (``evaluations.npz``, single blocks) or a chained track, ``"tower"`` (whole
        builds, ``evaluations_tower.npz``) or ``"chain"``
    """
    if track not in TRACKS:
        raise ValueError(f"track must be one of {list(TRACKS)}, got {track!r}")
    path = Path(run)
    path = evaluations_file(path, track) if path.is_dir() else path
    if not path.is_file():
        raise FileNotFoundError(f"no {evaluations_file(Path(), track).name} at {str(run)!r}: give a run folder of "
                                f"train.py{'' if track == 'single' else ' whose YAML has chain_eval'}")
    steps, successes = read_evaluations(path.parent, track)
    return np.asarray(steps), np.asarray(successes)


def expand_runs(spec: str) -> list[str]:
    """The run folders of ``RUN[,RUN...]``, each a path or a glob (matches sorted, ``*.abandoned-N`` skipped).

    :raise FileNotFoundError: a glob matches no run folder
    :raise ValueError: an empty entry (``A,,B``)
    """
    runs: list[str] = []
    for part in (p.strip() for p in spec.split(",")):
        if not part:
            raise ValueError(f"empty run in {spec!r}: expected RUN[,RUN...]")
        if _GLOB_CHARS & set(part):
            matches = [m for m in sorted(glob.glob(part)) if ".abandoned-" not in Path(m).name]
            if not matches:
                raise FileNotFoundError(f"{part!r} matches no run folder")
            runs += matches
        else:
            runs.append(part)
    return runs


def curves_figure(groups: dict[str, list[tuple[np.ndarray, np.ndarray]]], expert_rate: float | None = None,
                  title: str = "JengaTower-v0, single-block placement", reps: int = DEFAULT_REPS,
                  seed: int = 0):
    """The figure: labels of one run with their Wilson bands, labels of several seeds as a mean with a
    bootstrap band over the seeds (module docstring).

    :param groups: label -> the (timesteps, successes (n, episodes)) of each of its runs, at least one
    :param expert_rate: the scripted expert's success rate, drawn as a reference line
    :param reps: bootstrap resamples of each multi-seed band
    :param seed: of the bootstrap
    :return: the figure (each multi-seed band's ``gid`` is ``band:<label>``)
    """
    from agents.plots import plot_learning_curve  # matplotlib: after the arguments are checked

    singles = {label: runs[0] for label, runs in groups.items() if len(runs) == 1}
    fig = plot_learning_curve(singles, expert_rate, title)
    ax = fig.axes[0]
    several = [(label, runs) for label, runs in groups.items() if len(runs) > 1]
    for k, (label, runs) in enumerate(several):
        colour = f"C{(len(singles) + k) % 10}"  # plot_learning_curve's lines took C0.. in order
        rates = [(np.asarray(steps), np.asarray(successes, dtype=float).reshape(len(steps), -1).mean(axis=1))
                 for steps, successes in runs]
        for steps, rate in rates:
            ax.plot(steps, rate, color=colour, lw=0.8, alpha=0.35)
        band = seed_curve_band(rates, reps, seed)
        ax.plot(band["timesteps"], band["mean"], color=colour, lw=2, marker="o", ms=3,
                label=f"{label}: mean of {band['seeds']} seeds, 95% bootstrap CI")
        ax.fill_between(band["timesteps"], band["ci95_low"], band["ci95_high"], color=colour, alpha=0.2,
                        gid=f"band:{label}")
    if several:
        ax.legend(loc="center right", fontsize=8)
    return fig


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python -m agents.curves`` / ``jenga-curves``. :return: 0 (bad arguments exit with 2)"""
    parser = argparse.ArgumentParser(prog="python -m agents.curves", description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR[,RUN_DIR...]",
                        help="a label and a run folder of train.py, or several (comma-separated, or a quoted glob) "
                             "for a mean over seeds")
    parser.add_argument("--output", required=True, help="PNG to write")
    parser.add_argument("--expert-rate", type=float, default=1.0,
                        help="the scripted expert's success rate, drawn as a line (default 1.0; <0: none)")
    parser.add_argument("--track", choices=TRACKS, default="single",
                        help="which periodic evaluation: single blocks (default), whole builds (tower: "
                             "evaluations_tower.npz, written with the YAML's chain_eval) or chains")
    parser.add_argument("--title", help="the figure's title (default: the track's)")
    parser.add_argument("--reps", type=int, default=DEFAULT_REPS,
                        help=f"bootstrap resamples of a multi-seed band (default {DEFAULT_REPS})")
    args = parser.parse_args(argv)
    if args.reps < 1:
        parser.error(f"--reps must be >= 1, got {args.reps}")
    groups: dict[str, list] = {}
    for item in args.runs:
        label, sep, spec = item.partition("=")
        if not sep or not label or not spec:
            parser.error(f"expected LABEL=RUN_DIR, got {item!r}")
        if label in groups:
            parser.error(f"label {label!r} given twice: list all its runs in one LABEL=RUN1,RUN2")
        try:
            groups[label] = [load_curve(run, args.track) for run in expand_runs(spec)]
        except (FileNotFoundError, ValueError) as exc:
            parser.error(str(exc))
    try:
        fig = curves_figure(groups, args.expert_rate if args.expert_rate >= 0 else None,
                            args.title or _TITLES[args.track], args.reps)
    except ValueError as exc:  # e.g. seeds evaluated at steps that share no range
        parser.error(str(exc))
    out = Path(args.output)
    atomic_write(out, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    seeds = sum(len(runs) for runs in groups.values())
    print(f"wrote {out} ({len(groups)} curves from {seeds} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
