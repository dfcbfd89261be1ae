"""Do two physics settings give every episode the same outcome? The acceptance check of a shortcut.

Reads two ``results.json`` files of ``jenga-evaluate`` that ran the same policies on the same seeds under
two physics settings (a reference, say ``physics:full``, and a candidate), and compares them episode by
episode: the same success flag, and the same blocks placed within ``--blocks-within`` (default 1).
Prints one line per policy and every episode that differs; exits 1 if any does.

Run: ``python bench/same_outcomes.py out/full/results.json out/candidate/results.json``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def compare(reference: dict, candidate: dict, blocks_within: int) -> tuple[list[str], list[str]]:
    """:return: a summary line per policy, and a line per episode whose outcome differs"""
    summary, differing = [], []
    for policy, episodes in reference["episodes"].items():
        if policy not in candidate["episodes"]:
            raise SystemExit(f"policy {policy!r} is in the reference but not in the candidate")
        theirs = {e["seed"]: e for e in candidate["episodes"][policy]}
        same = 0
        for ours in episodes:
            other = theirs.get(ours["seed"])
            if other is None:
                raise SystemExit(f"{policy}: seed {ours['seed']} is in the reference but not in the candidate")
            close = abs(ours["blocks_placed"] - other["blocks_placed"]) <= blocks_within
            if ours["success"] == other["success"] and close:
                same += 1
            else:
                differing.append(f"{policy} seed {ours['seed']}: success {ours['success']} -> {other['success']}, "
                                 f"blocks {ours['blocks_placed']} -> {other['blocks_placed']}")
        successes = [sum(e["success"] for e in group) for group in (episodes, candidate["episodes"][policy])]
        summary.append(f"{policy}: {same}/{len(episodes)} episodes with the same outcome; successes "
                       f"{successes[0]} -> {successes[1]}")
    return summary, differing


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reference", type=Path, help="results.json of the reference physics")
    ap.add_argument("candidate", type=Path, help="results.json of the candidate physics, same policies and seeds")
    ap.add_argument("--blocks-within", type=int, default=1, help="blocks placed may differ by this (default 1)")
    args = ap.parse_args(argv)
    reference, candidate = (json.loads(path.read_text()) for path in (args.reference, args.candidate))
    for side, data in (("reference", reference), ("candidate", candidate)):
        print(f"{side}: {data['settings']['env_kwargs']}")
    summary, differing = compare(reference, candidate, args.blocks_within)
    print("\n".join(summary + differing))
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main())
