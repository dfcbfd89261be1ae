"""Learning curves of several training runs in one PNG.

``python -m agents.curves LABEL=RUN_DIR [LABEL=RUN_DIR ...] --output curve.png`` reads each run's
``evaluations.npz`` (written by ``train.py``: success of the fixed-seed evaluation episodes every
``--eval-freq`` steps) and plots success rate against training steps, each evaluation with its
95% Wilson interval as a band (:func:`jenga_gym.stats.wilson_interval`, the interval of the
evaluation tables too), and the scripted expert's rate as a reference line.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from agents.cli import atomic_write

__all__ = ["load_curve", "main"]


def load_curve(run: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(timesteps (n,), successes (n, episodes)) of a run folder (or its ``evaluations.npz``)."""
    path = Path(run)
    path = path / "evaluations.npz" if path.is_dir() else path
    if not path.is_file():
        raise FileNotFoundError(f"no evaluations.npz at {str(run)!r}: give a run folder of train.py")
    with np.load(path) as data:
        return data["timesteps"], data["successes"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m agents.curves", description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR", help="a label and a run folder of train.py")
    parser.add_argument("--output", required=True, help="PNG to write")
    parser.add_argument("--expert-rate", type=float, default=1.0,
                        help="the scripted expert's success rate, drawn as a line (default 1.0; <0: none)")
    parser.add_argument("--title", default="JengaTower-v0, single-block placement")
    args = parser.parse_args(argv)
    curves = {}
    for item in args.runs:
        label, sep, run = item.partition("=")
        if not sep or not label or not run:
            parser.error(f"expected LABEL=RUN_DIR, got {item!r}")
        try:
            curves[label] = load_curve(run)
        except FileNotFoundError as exc:
            parser.error(str(exc))
    from jenga_gym.plots import plot_learning_curve

    fig = plot_learning_curve(curves, args.expert_rate if args.expert_rate >= 0 else None, args.title)
    out = Path(args.output)
    atomic_write(out, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    print(f"wrote {out} ({len(curves)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
