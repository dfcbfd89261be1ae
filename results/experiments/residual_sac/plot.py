"""Each run's periodic evaluations (``log.jsonl`` of run.py) as two panels: complete 3-block episodes, and
steps per block over the complete ones, with the clone's pace and the aim (25% fewer steps than the
scripted expert) drawn across.

Run from the checkout: ``python results/experiments/residual_sac/plot.py OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from agents.io import atomic_write  # noqa: E402

EXPERT_RESULTS = Path("results/whole_tower_20/results.json")  # the expert's 20 whole towers, seeds 0..19


def expert_steps_per_block(results: Path = EXPERT_RESULTS) -> float:
    """The scripted expert's mean steps per block over its complete whole builds."""
    complete = [e for e in json.loads(results.read_text())["episodes"]["scripted"] if e["success"]]
    return sum(e["steps"] / e["blocks_to_place"] for e in complete) / len(complete)


def evaluations(run: Path) -> list[dict]:
    """The periodic evaluations of one run, in order of env steps."""
    rows = [json.loads(line) for line in (run / "log.jsonl").read_text().splitlines() if line.strip()]
    return sorted((r for r in rows if "step" in r), key=lambda r: r["step"])


def main(argv: list[str]) -> int:
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    out = Path(argv[0])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for spec in argv[1:]:
        label, run = spec.split("=", 1)
        rows = evaluations(Path(run))
        steps = [r["step"] / 1000 for r in rows]
        top.plot(steps, [100 * r["success"] for r in rows], marker="o", label=label)
        bottom.plot(steps, [r["steps_per_block_success"] for r in rows], marker="o", label=label)
    top.set_ylabel("complete 3-block episodes (%)")
    top.set_ylim(-5, 105)
    bottom.axhline(0.75 * expert_steps_per_block(), color="k", linestyle="--", linewidth=1,
                   label="aim: 25% fewer steps than the expert")
    bottom.set_ylabel("steps per block (complete episodes)")
    bottom.set_xlabel("online env steps (thousands)")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    bottom.legend(fontsize=8)
    fig.tight_layout()
    atomic_write(out, lambda path: fig.savefig(path, dpi=120, format="png"))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
