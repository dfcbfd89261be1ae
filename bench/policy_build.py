"""Benchmark: a whole build driven by a trained model, against the same build driven by the expert.

``python bench/policy_build.py [--model models/bc_sac_JengaTower-v0.zip] [--builds N] [--seed S] [--json PATH]``

What every learned evaluation, DAgger round and recording pays per step is the env step plus the model's
``predict``. Each round builds the 54-block tower from an empty table three times on the same reset seed
(S + round), in an order rotated from round to round: with the scripted expert; with the model through
SB3's ``model.predict``; and with it through :func:`agents.inference.lean`, the one-observation path every
rollout of the project uses. Each build is :func:`agents.rollout.run_episode`, its wall time the policy's and
the env's.
Printed: wall seconds per build, each model build's ratio to the expert's build of the same round (the aim
of issue 18 is <= 1.2x for the lean path), the mean time of one predict call, and whether the two model
builds took the same steps and placed the same blocks (they must: the lean path's actions are
bit-identical). Ratios are medians over the rounds; absolute times drift with load.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from common import REPO_ROOT, add_json_argument, aim, load_avg, machine_info, quiet_stdout, write_results

with quiet_stdout():
    import gymnasium as gym
    import pybullet  # noqa: F401  (its banner goes to fd 1 on import)

    import jenga_gym  # registers JengaTower-v0
    from agents.inference import lean
    from agents.policies import algo_of_model, load_policy
    from agents.rollout import run_episode
    from agents.scripted import ScriptedExpert

AIM_RATIO = 1.2  # issue 18: a model's whole build within 1.2x the expert's wall time


class _Timed:
    """A policy whose ``predict`` calls are timed; it has no SB3 ``policy`` of its own, so
    :func:`agents.rollout.run_episode` leaves it as it is (no lean path added)."""

    def __init__(self, predict):
        self._predict, self.seconds = predict, 0.0

    def predict(self, obs, deterministic=True):
        start = time.perf_counter()
        out = self._predict(obs, deterministic=True)
        self.seconds += time.perf_counter() - start
        return out


def build(env, predict, seed: int) -> dict:
    """One whole build (:func:`agents.rollout.run_episode`; its wall time includes the empty table's ~1 ms
    reset), and the mean time of one ``predict`` call."""
    timed = _Timed(predict)
    result = run_episode(timed, env, seed, None)
    return {"wall": result.wall_time, "steps": result.steps, "predict_ms": 1e3 * timed.seconds / result.steps,
            "placed": result.blocks_placed, "built": result.success}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default=str(REPO_ROOT / "models" / "bc_sac_JengaTower-v0.zip"),
                        help="a saved SB3 model (its action mode is read from the file name: '_joint' or not)")
    parser.add_argument("--builds", type=int, default=2, help="rounds (default 2)")
    parser.add_argument("--seed", type=int, default=0, help="reset seed of round 1 (default 0)")
    add_json_argument(parser)
    args = parser.parse_args(argv)
    if args.builds < 1:
        parser.error(f"--builds must be >= 1, got {args.builds}")
    if not Path(args.model).is_file():
        parser.error(f"--model {args.model!r} does not exist")
    mode = "joint" if "_joint" in Path(args.model).name else "cartesian"
    print(machine_info(("numpy", "pybullet", "gymnasium", "torch", "stable-baselines3")))
    print(f"model {Path(args.model).name} ({algo_of_model(args.model)}, {mode} mode); load avg {load_avg()}")
    env = gym.make(jenga_gym.ENV_ID, action_mode=mode, blocks_per_episode=54, start_layers=0)
    model = load_policy(args.model, env)
    policies = {"expert": ScriptedExpert.for_env(env).predict, "model.predict": model.predict,
                "lean": lean(model).predict}
    names = list(policies)
    rows: dict[str, list[dict]] = {name: [] for name in names}
    for r in range(args.builds):
        for name in names[r % len(names):] + names[:r % len(names)]:
            row = build(env, policies[name], args.seed + r)
            rows[name].append(row)
            print(f"round {r + 1}/{args.builds} {name}: {row['wall']:.1f} s, {row['steps']} steps, "
                  f"{row['predict_ms']:.3f} ms per predict, placed {row['placed']}/54, built {row['built']}",
                  flush=True)
    med = statistics.median
    print()
    print(f"whole 54-block build from an empty table, median of {args.builds} rounds")
    header = f"{'policy':<14} {'wall s':>7} {'x expert':>9} {'ms/predict':>11} {'steps':>6} {'placed':>7}"
    print(header)
    print("-" * len(header))
    figures = {}
    for name in names:
        mine = rows[name]
        ratio = med(row["wall"] / base["wall"] for row, base in zip(mine, rows["expert"], strict=True))
        figures[name] = {"wall": med(r["wall"] for r in mine), "x_expert": ratio,
                         "predict_ms": med(r["predict_ms"] for r in mine), "steps": med(r["steps"] for r in mine),
                         "placed_min": min(r["placed"] for r in mine)}
        print(f"{name:<14} {figures[name]['wall']:>7.1f} {ratio:>8.2f}x {figures[name]['predict_ms']:>11.3f} "
              f"{figures[name]['steps']:>6.0f} {figures[name]['placed_min']:>4}/54")
    same = all((a["steps"], a["placed"]) == (b["steps"], b["placed"])
               for a, b in zip(rows["model.predict"], rows["lean"], strict=True))
    lean_ratio = med(row["wall"] / base["wall"] for row, base in zip(rows["lean"], rows["expert"], strict=True))
    print(f"lean and model.predict builds the same (steps, blocks placed): {same}")
    print(f"aim (lean): <= {AIM_RATIO:.1f}x the expert's build: {lean_ratio:.2f}x "
          f"{'met' if lean_ratio <= AIM_RATIO else 'NOT met'}")
    figures["lean_builds_as_predict"] = same
    measured = (f"{lean_ratio:.2f}x ({figures['lean']['wall']:.1f} s / {figures['expert']['wall']:.1f} s; "
                f"`model.predict` {figures['model.predict']['x_expert']:.2f}x)")
    write_results(args.json, "policy_build", vars(args), figures,
                  [aim("a whole build by the shipped clone through `agents.inference.lean`, wall time over the "
                       "expert's", measured, f"<= {AIM_RATIO:.1f}x", lean_ratio <= AIM_RATIO)])
    print(f"load avg at the end {load_avg()}")
    env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
