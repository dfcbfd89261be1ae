"""One evaluation for every policy: the same seeds, the same success definition.

``python -m agents.evaluate --policy scripted --policy random --episodes 100 --output out/eval``
prints one table and writes ``results.json``, ``results.md`` and ``success.png`` to the folder.
Episode ``i`` uses seed ``--seed + i``; with ``start_layers`` "random" (the default) episode ``i``
starts on layer ``i mod (max + 1)``, so every layer is covered evenly whatever the count.
Besides the table's numbers, ``results.json`` keeps each episode, and of those that ended with a block
unplaced, where that block was left (``unplaced``) and the medians of it (``unplaced_start_xy_mm``: its
x-y error to the slot when it came up, ``unplaced_end_xy_mm``: at the end, ``unplaced_held_at_end``).

The episodes run one after another, in ``--n-envs`` worker processes of this machine, or as Ray tasks of
one CPU each with ``--ray-address`` (:mod:`agents.distributed`: ``local`` for this machine's cores, ``auto``
or ``HOST:PORT`` for a cluster). Each way gives the same episodes, so the same table; only the wall times
differ. A worker (process or Ray worker) keeps its environment and policy from one episode to the next.
On a cluster, a model file must be at the same path on every machine (a shared filesystem).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict
from multiprocessing import get_context
from pathlib import Path

import gymnasium as gym
import numpy as np
from rich.console import Console
from rich.table import Table
from tqdm import tqdm

from agents.cli import EnvKwargsAction
from agents.distributed import RayConnectionError, TaskError, WorkerCache, add_ray_argument, ray_map
from agents.io import atomic_write
from agents.policies import ALGOS, RandomPolicy, load_policy
from agents.rollout import EpisodeResult, episode_options, run_episode
from agents.stats import wilson_interval
from agents.video import make_video_env, record_video
from jenga_gym import ENV_ID
from jenga_gym.envs.jenga_tower import IMAGE_ONLY_MODES
from jenga_gym.extras import exits_on_missing_extra

__all__ = ["EpisodeResult", "run_episode", "evaluate", "summarize", "write_outputs", "wilson_interval", "main"]


# -- workers (one environment and policy per process, reused across its episodes) -------------
_WORKER = WorkerCache()


def _policy_source(spec: str) -> str:
    """Where a worker loads ``spec`` from: a model's absolute path (a Ray worker's working directory need not be
    this process's), ``scripted`` and ``random`` as they are."""
    return spec if spec in ("scripted", "random") else str(Path(spec).resolve())


def _worker_episode(task: tuple) -> EpisodeResult:
    """One episode: ``(name, source, algo, env_id, env_kwargs, seed, index)``; the environment and policy of
    the previous episode in this process are reused when they are the same."""
    spec, source, algo, env_id, env_kwargs, seed, index = task
    key = (source, algo, env_id, json.dumps(env_kwargs, sort_keys=True))

    def make() -> dict:
        env = gym.make(env_id, **env_kwargs)
        return {"env": env, "policy": load_policy(source, env, algo, seed=seed)}

    kept = _WORKER.get(key, make)
    env, policy = kept["env"], kept["policy"]
    if isinstance(policy, RandomPolicy):
        policy.seed(seed)
    return run_episode(policy, env, seed, episode_options(env, env_kwargs, index), name=spec)


def evaluate(policies: list[str], env_kwargs: dict | None = None, episodes: int = 100, seed: int = 0,
             n_envs: int = 1, algo: str | None = None, env_id: str = ENV_ID, progress: bool = True,
             ray_address: str | None = None) -> dict[str, list[EpisodeResult]]:
    """Evaluate each policy on the same ``episodes`` seeds.

    :param policies: ``"scripted"``, ``"random"`` or paths of saved SB3 models
    :param env_kwargs: keyword arguments of the environment
    :param n_envs: worker processes (episodes are independent, so they run in parallel)
    :param ray_address: run the episodes as Ray tasks of one CPU each there (an
        :func:`agents.distributed.check_ray_address` value; ``n_envs`` must then be 1); a task whose worker
        dies is run again, and the episodes already finished are kept
    :return: the episode results of each policy, in seed order (the same whichever way they ran)
    :raise agents.distributed.TaskError: with ``ray_address``, when an episode raised (after the others ran)
    :raise agents.distributed.RayConnectionError: no Ray runtime could be started or joined at ``ray_address``
    """
    env_kwargs = dict(env_kwargs or {})
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if n_envs < 1:
        raise ValueError(f"n_envs must be >= 1, got {n_envs}")
    if ray_address is not None and n_envs != 1:
        raise ValueError(f"n_envs ({n_envs}) and ray_address ({ray_address!r}) are exclusive: Ray gives each "
                         f"episode its own CPU")
    _check_policies(policies, env_id, env_kwargs, algo)
    tasks = [(spec, _policy_source(spec), algo, env_id, _env_kwargs_of(spec, env_kwargs), seed + i, i)
             for spec in policies for i in range(episodes)]
    results: dict[str, list[EpisodeResult]] = {spec: [] for spec in policies}
    if ray_address is not None:

        for r in ray_map(_worker_episode, tasks, ray_address, desc="episodes", progress=progress):
            results[r.policy].append(r)
        return results
    bar = _progress(len(tasks), progress)
    if n_envs == 1:
        for task in tasks:
            r = _worker_episode(task)
            results[r.policy].append(r)
            bar.update(1)
        _WORKER.clear()
    else:
        with ProcessPoolExecutor(max_workers=n_envs, mp_context=get_context("spawn")) as pool:
            # One policy's episodes in a row per chunk keeps each worker's policy loaded.
            chunk = max(1, len(tasks) // (4 * n_envs))
            for r in pool.map(_worker_episode, tasks, chunksize=chunk):
                results[r.policy].append(r)
                bar.update(1)
    bar.close()
    return results


def _env_kwargs_of(spec: str, env_kwargs: dict) -> dict:
    """The environment a policy acts in: the given one, except that the scripted expert, which reads the
    state, sees an image-only ``obs_mode``'s episodes through the state (the cameras change no physics, so
    the episodes and the success metric are the same)."""
    if spec == "scripted" and env_kwargs.get("obs_mode", "state") in IMAGE_ONLY_MODES:
        return {**env_kwargs, "obs_mode": "state"}
    return env_kwargs


def _check_policies(policies: list[str], env_id: str, env_kwargs: dict, algo: str | None) -> None:
    """Fail before the long run: every policy must load for this environment."""
    for spec in policies:
        env = gym.make(env_id, **_env_kwargs_of(spec, env_kwargs))
        try:
            load_policy(spec, env, algo)
        finally:
            env.close()


def _progress(total: int, enabled: bool):
    return tqdm(total=total, desc="episodes", unit="ep", disable=not enabled, file=sys.stderr)


def summarize(results: dict[str, list[EpisodeResult]]) -> dict[str, dict]:
    """The table's numbers for each policy."""
    summary = {}
    for name, episodes in results.items():
        placed = sum(e.blocks_placed for e in episodes)
        attempted = sum(e.blocks_to_place for e in episodes)
        errors = [err for e in episodes for err in e.errors]
        tower = [e for e in episodes if e.completes_tower]
        lo, hi = wilson_interval(placed, attempted)
        row = {
            "episodes": len(episodes),
            "blocks_attempted": attempted,
            "blocks_placed": placed,
            "block_success": placed / attempted if attempted else 0.0,
            "block_success_ci95": [lo, hi],
            "episode_success": float(np.mean([e.success for e in episodes])),
            "tower_episodes": len(tower),
            "tower_success": float(np.mean([e.success for e in tower])) if tower else None,
            "tower_success_ci95": list(wilson_interval(sum(e.success for e in tower), len(tower))) if tower else None,
            "xy_error_mm": 1000 * float(np.mean([e["xy"] for e in errors])) if errors else None,
            "z_error_mm": 1000 * float(np.mean([abs(e["z"]) for e in errors])) if errors else None,
            "yaw_error_deg": math.degrees(float(np.mean([e["yaw"] for e in errors]))) if errors else None,
            "collapse_rate": float(np.mean([e.collapsed for e in episodes])),
            "steps_per_block": sum(e.steps for e in episodes) / max(placed, 1) if placed else None,
            "sim_seconds_per_block": sum(e.sim_time for e in episodes) / placed if placed else None,
            "wall_seconds": float(sum(e.wall_time for e in episodes)),
            "start_layers": sorted({e.start_layers for e in episodes}),
            **_unplaced_summary([e.unplaced for e in episodes if e.unplaced is not None]),
        }
        summary[name] = row
    return summary


def _unplaced_summary(unplaced: list[dict]) -> dict:
    """How far from their slots the episodes' last, unplaced blocks were left (medians, mm): a from-scratch
    policy that lets go at once leaves its block about where it came up."""
    if not unplaced:
        return {"unplaced_blocks": 0, "unplaced_start_xy_mm": None, "unplaced_end_xy_mm": None,
                "unplaced_held_at_end": None}
    return {
        "unplaced_blocks": len(unplaced),
        "unplaced_start_xy_mm": 1000 * float(np.median([u["start_xy"] for u in unplaced])),
        "unplaced_end_xy_mm": 1000 * float(np.median([u["xy"] for u in unplaced])),
        "unplaced_held_at_end": float(np.mean([u["held"] for u in unplaced])),
    }


_COLUMNS = (
    ("policy", "policy"),
    ("blocks placed", "blocks"),
    ("per-block success [95% CI]", "success"),
    ("whole tower", "tower"),
    ("xy error mm", "xy_error_mm"),
    ("z error mm", "z_error_mm"),
    ("yaw error deg", "yaw_error_deg"),
    ("collapse", "collapse_rate"),
    ("steps/block", "steps_per_block"),
    ("sim s/block", "sim_seconds_per_block"),
)


def table_rows(summary: dict[str, dict]) -> list[list[str]]:
    def num(v, fmt="{:.2f}") -> str:
        return "-" if v is None else fmt.format(v)

    rows = []
    for name, s in summary.items():
        lo, hi = s["block_success_ci95"]
        tower = "-" if s["tower_success"] is None else f"{s['tower_success']:.0%} of {s['tower_episodes']}"
        rows.append([
            name, f"{s['blocks_placed']}/{s['blocks_attempted']}", f"{s['block_success']:.1%} [{lo:.1%}, {hi:.1%}]",
            tower, num(s["xy_error_mm"]), num(s["z_error_mm"]), num(s["yaw_error_deg"]),
            f"{s['collapse_rate']:.1%}", num(s["steps_per_block"], "{:.0f}"), num(s["sim_seconds_per_block"], "{:.1f}"),
        ])
    return rows


def markdown_table(summary: dict[str, dict]) -> str:
    header = [c for c, _ in _COLUMNS]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in table_rows(summary)]
    return "\n".join(lines)


def print_table(summary: dict[str, dict], title: str = "") -> None:
    table = Table(title=title or None)
    for column, _ in _COLUMNS:
        table.add_column(column, justify="left" if column == "policy" else "right")
    for row in table_rows(summary):
        table.add_row(*row)
    Console(width=200).print(table)


def write_outputs(summary: dict[str, dict], results: dict[str, list[EpisodeResult]], out_dir: str | Path,
                  settings: dict) -> list[Path]:
    """``results.json`` (summary, settings, every episode), ``results.md`` and ``success.png``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    payload = {"settings": settings, "summary": summary,
               "episodes": {k: [asdict(e) for e in v] for k, v in results.items()}}
    atomic_write(out / "results.json", lambda tmp: tmp.write_text(json.dumps(payload, indent=2)))
    md = f"# Evaluation\n\nsettings: `{json.dumps(settings)}`\n\n{markdown_table(summary)}\n"
    atomic_write(out / "results.md", lambda tmp: tmp.write_text(md))
    png = out / "success.png"
    _bar_chart(summary, png)
    return [out / "results.json", out / "results.md", png]


def _bar_chart(summary: dict[str, dict], path: Path) -> None:
    from matplotlib.figure import Figure  # matplotlib only when a chart is written

    names = list(summary)
    fig = Figure(figsize=(max(4.0, 1.6 * len(names) + 2), 3.6), dpi=100)
    ax = fig.add_subplot()
    x = np.arange(len(names))
    rate = np.array([summary[n]["block_success"] for n in names])
    ci = np.array([summary[n]["block_success_ci95"] for n in names]).T
    ax.bar(x - 0.2, rate, 0.4, yerr=np.maximum(0.0, [rate - ci[0], ci[1] - rate]), capsize=4,
           label="per-block success (95% CI)",
           color="#4c72b0")
    collapse = [summary[n]["collapse_rate"] for n in names]
    ax.bar(x + 0.2, collapse, 0.4, label="collapse rate", color="#c44e52")
    # A model file by its name without the environment's suffix: models/bc_sac_JengaTower-v0.zip is bc_sac.
    ax.set_xticks(x, [Path(n).stem.removesuffix(f"_{ENV_ID}") if n.endswith(".zip") else n for n in names])
    ax.set_ylim(0, 1.25)  # room for the legend above the bars
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_ylabel("rate")
    ax.legend(loc="upper center", ncol=2, fontsize=8)
    ax.set_title(f"{ENV_ID}: the same seeds for every policy")
    fig.tight_layout()
    atomic_write(path, fig.savefig)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m agents.evaluate", description=__doc__.splitlines()[0])
    parser.add_argument("--policy", action="append", required=True,
                        help="'scripted', 'random' or a saved SB3 model (.zip); repeat to compare on the same seeds")
    parser.add_argument("--algo", choices=ALGOS,
                        help="algorithm of the model files (default: read from each file)")
    parser.add_argument("--env", default=ENV_ID, help="environment id")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments, e.g. blocks_per_episode:54 start_layers:0 action_mode:joint")
    parser.add_argument("--episodes", type=int, default=100, help="episodes per policy (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    parser.add_argument("--n-envs", type=int, help="parallel worker processes on this machine (default 1)")
    add_ray_argument(parser, "the episodes")
    parser.add_argument("--output", help="folder for results.json, results.md and success.png")
    parser.add_argument("--video", help="also render the first episode of the first policy to this .gif/.mp4")
    parser.add_argument("--frame-every", type=int,
                        help="with --video, keep every N-th step (default: real time at 12 fps)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python -m agents.evaluate`` / ``jenga-evaluate``. :return: the exit code, 0 (bad arguments exit with 2)"""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    if args.n_envs is not None and args.n_envs < 1:
        parser.error(f"--n-envs must be >= 1, got {args.n_envs}")
    if args.n_envs is not None and args.ray_address is not None:
        parser.error(f"--n-envs and --ray-address are mutually exclusive: --n-envs {args.n_envs} runs the episodes "
                     f"in {args.n_envs} processes here, --ray-address {args.ray_address} as Ray tasks of one CPU "
                     f"each (local:N for N CPUs of this machine); give one of them")
    if args.video and Path(args.video).suffix.lower() not in (".gif", ".mp4"):
        parser.error(f"--video must end in .gif or .mp4, got {args.video!r}")
    if args.frame_every is not None and args.frame_every < 1:
        parser.error(f"--frame-every must be >= 1, got {args.frame_every}")
    start = time.perf_counter()
    try:
        results = evaluate(args.policy, args.env_kwargs, args.episodes, args.seed, args.n_envs or 1, args.algo,
                           args.env, progress=not args.no_progress, ray_address=args.ray_address)
    except (ValueError, FileNotFoundError, RayConnectionError) as exc:
        parser.exit(2, f"error: {exc}\n")
    except TaskError as exc:
        parser.exit(1, f"error: {exc}\n")
    summary = summarize(results)
    settings = {"env": args.env, "env_kwargs": args.env_kwargs, "episodes": args.episodes, "seed": args.seed,
                "wall_seconds": round(time.perf_counter() - start, 1)}
    if args.ray_address is not None:  # how it ran; without the flag the settings are as they always were
        settings["ray_address"] = args.ray_address
    kwargs = " ".join(f"{k}:{v}" for k, v in args.env_kwargs.items())
    print_table(summary, title=f"{args.env} {kwargs}".strip() + f": {args.episodes} episodes per policy, seeds "
                               f"{args.seed}..{args.seed + args.episodes - 1}")
    if args.output:
        for path in write_outputs(summary, results, args.output, settings):
            print(f"wrote {path}")
    if args.video:
        env = make_video_env(args.env_kwargs, env_id=args.env)
        try:
            policy = load_policy(args.policy[0], env, args.algo, args.seed)
            recorded = record_video(policy, env, args.video, args.seed, episode_options(env, args.env_kwargs, 0),
                                    frame_every=args.frame_every)
        finally:
            env.close()
        print(f"wrote {args.video} ({recorded.frames} frames)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
