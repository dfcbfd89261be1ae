"""One evaluation for every policy: the same seeds, the same success definition.

``python -m agents.evaluate --policy scripted --policy random --episodes 100 --output out/eval``
prints one table and writes ``results.json``, ``results.md`` and ``success.png`` to the folder.
Episode ``i`` uses seed ``--seed + i``; with ``start_layers`` "random" (the default) episode ``i``
starts on layer ``i mod (max + 1)``, so every layer is covered evenly whatever the count.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from multiprocessing import get_context
from pathlib import Path

import gymnasium as gym
import numpy as np

from agents.cli import EnvKwargsAction, atomic_write

__all__ = ["EpisodeResult", "run_episode", "evaluate", "summarize", "write_outputs", "wilson_interval", "main"]


@dataclass
class EpisodeResult:
    """What one episode of one policy achieved."""

    policy: str
    seed: int
    start_layers: int
    blocks_to_place: int
    blocks_placed: int
    success: bool
    collapsed: bool
    completes_tower: bool
    tower_stood: bool | None
    steps: int
    sim_time: float
    wall_time: float
    errors: list[dict[str, float]] = field(default_factory=list)


def wilson_interval(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """95% Wilson score interval of a success rate."""
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    denom = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def episode_options(env: gym.Env, env_kwargs: dict, index: int) -> dict | None:
    """Reset options of episode ``index``: layers spread evenly when start_layers is random."""
    if env_kwargs.get("start_layers", "random") != "random":
        return None
    return {"start_layers": index % (env.unwrapped.max_start_layers + 1)}


def run_episode(policy, env: gym.Env, seed: int, options: dict | None, name: str = "",
                frames: list | None = None, frame_every: int = 2) -> EpisodeResult:
    """Run one episode to its end; append rendered frames to ``frames`` when given."""
    start = time.perf_counter()
    obs, info = env.reset(seed=seed, options=options)
    steps = 0
    while True:
        action, _ = policy.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        if frames is not None and steps % frame_every == 0:
            frames.append(env.render())
        steps += 1
        if terminated or truncated:
            break
    base = env.unwrapped
    completes = base.layers_at_start * base.layout.blocks_per_layer + base.blocks_per_episode == base.layout.n_blocks
    return EpisodeResult(
        policy=name, seed=seed, start_layers=info["start_layers"], blocks_to_place=info["blocks_to_place"],
        blocks_placed=info["blocks_placed"], success=bool(info["is_success"]), collapsed=bool(info["collapsed"]),
        completes_tower=bool(completes), tower_stood=info["tower_stood"], steps=steps, sim_time=float(info["sim_time"]),
        wall_time=time.perf_counter() - start, errors=list(info["placement_errors"]),
    )


# -- workers (one environment and policy per process, reused across its episodes) -------------
_WORKER: dict = {}


def _worker_episode(task: tuple) -> EpisodeResult:
    import jenga_gym  # noqa: F401  (registers the environment in a spawned process)
    from agents.policies import RandomPolicy, load_policy

    spec, algo, env_id, env_kwargs, seed, index = task
    key = (spec, algo, env_id, json.dumps(env_kwargs, sort_keys=True))
    if _WORKER.get("key") != key:
        if "env" in _WORKER:
            _WORKER["env"].close()
        env = gym.make(env_id, **env_kwargs)
        _WORKER.update(key=key, env=env, policy=load_policy(spec, env, algo, seed=seed))
    env, policy = _WORKER["env"], _WORKER["policy"]
    if isinstance(policy, RandomPolicy):
        policy.seed(seed)
    return run_episode(policy, env, seed, episode_options(env, env_kwargs, index), name=spec)


def evaluate(policies: list[str], env_kwargs: dict | None = None, episodes: int = 100, seed: int = 0,
             n_envs: int = 1, algo: str | None = None, env_id: str = "JengaTower-v0",
             progress: bool = True) -> dict[str, list[EpisodeResult]]:
    """Evaluate each policy on the same ``episodes`` seeds.

    :param policies: ``"scripted"``, ``"random"`` or paths of saved SB3 models
    :param env_kwargs: keyword arguments of the environment
    :param n_envs: worker processes (episodes are independent, so they run in parallel)
    :return: the episode results of each policy
    """
    env_kwargs = dict(env_kwargs or {})
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if n_envs < 1:
        raise ValueError(f"n_envs must be >= 1, got {n_envs}")
    _check_policies(policies, env_id, env_kwargs, algo)
    tasks = [(spec, algo, env_id, env_kwargs, seed + i, i) for spec in policies for i in range(episodes)]
    bar = _progress(len(tasks), progress)
    results: dict[str, list[EpisodeResult]] = {spec: [] for spec in policies}
    if n_envs == 1:
        for task in tasks:
            r = _worker_episode(task)
            results[r.policy].append(r)
            bar.update(1)
        _WORKER.pop("env").close()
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


def _check_policies(policies: list[str], env_id: str, env_kwargs: dict, algo: str | None) -> None:
    """Fail before the long run: every policy must load for this environment."""
    import jenga_gym  # noqa: F401
    from agents.policies import load_policy

    env = gym.make(env_id, **env_kwargs)
    try:
        for spec in policies:
            load_policy(spec, env, algo)
    finally:
        env.close()


def _progress(total: int, enabled: bool):
    from tqdm import tqdm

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
        }
        summary[name] = row
    return summary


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
    from rich.console import Console
    from rich.table import Table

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
    from matplotlib.figure import Figure

    names = list(summary)
    fig = Figure(figsize=(max(4.0, 1.6 * len(names) + 2), 3.6), dpi=100)
    ax = fig.add_subplot()
    x = np.arange(len(names))
    rate = np.array([summary[n]["block_success"] for n in names])
    ci = np.array([summary[n]["block_success_ci95"] for n in names]).T
    ax.bar(x - 0.2, rate, 0.4, yerr=np.maximum(0.0, [rate - ci[0], ci[1] - rate]), capsize=4, label="per-block success (95% CI)",
           color="#4c72b0")
    collapse = [summary[n]["collapse_rate"] for n in names]
    ax.bar(x + 0.2, collapse, 0.4, label="collapse rate", color="#c44e52")
    ax.set_xticks(x, [Path(n).stem if n.endswith(".zip") else n for n in names])
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("rate")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("JengaTower-v0: the same seeds for every policy")
    fig.tight_layout()
    atomic_write(path, fig.savefig)


def record_video(policy_spec: str, path: str, env_kwargs: dict, seed: int, algo: str | None = None,
                 env_id: str = "JengaTower-v0", fps: int = 12, size: int = 320, frame_every: int | None = None,
                 final_frame: str | None = None) -> tuple[EpisodeResult, int]:
    """Render one episode of a policy to an MP4 or GIF (every ``frame_every``-th step; default
    real time at ``fps``), and its last frame to ``final_frame`` (PNG) if given.

    :return: the episode's result and the number of frames written
    """
    import imageio.v2 as imageio

    import jenga_gym  # noqa: F401
    from agents.policies import load_policy

    suffix = Path(path).suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"video path must end in .gif or .mp4, got {path!r}")
    kwargs = dict(env_kwargs, render_mode="rgb_array", render_size=(size, size))
    env = gym.make(env_id, **kwargs)
    policy = load_policy(policy_spec, env, algo, seed)
    frames: list = []
    every = frame_every or max(1, round(env.metadata["render_fps"] / fps))
    result = run_episode(policy, env, seed, episode_options(env, env_kwargs, 0), name=policy_spec,
                         frames=frames, frame_every=every)
    frames.append(env.render())
    env.close()
    if final_frame:
        Path(final_frame).parent.mkdir(parents=True, exist_ok=True)
        imageio.imwrite(final_frame, frames[-1])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".gif":
        imageio.mimsave(path, frames, duration=1000 / fps, loop=0)
    else:
        imageio.mimsave(path, frames, fps=fps, macro_block_size=1)
    return result, len(frames)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m agents.evaluate", description=__doc__.splitlines()[0])
    parser.add_argument("--policy", action="append", required=True,
                        help="'scripted', 'random' or a saved SB3 model (.zip); repeat to compare on the same seeds")
    parser.add_argument("--algo", choices=["sac", "td3", "ddpg", "ppo", "tqc"],
                        help="algorithm of the model files (default: read from each file)")
    parser.add_argument("--env", default="JengaTower-v0", help="environment id")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments, e.g. blocks_per_episode:54 start_layers:0 action_mode:joint")
    parser.add_argument("--episodes", type=int, default=100, help="episodes per policy (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    parser.add_argument("--n-envs", type=int, default=1, help="parallel worker processes (default 1)")
    parser.add_argument("--output", help="folder for results.json, results.md and success.png")
    parser.add_argument("--video", help="also render the first episode of the first policy to this .gif/.mp4")
    parser.add_argument("--frame-every", type=int, help="with --video, keep every N-th step (default: real time at 12 fps)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def main(argv: list[str] | None = None) -> dict[str, dict]:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    if args.n_envs < 1:
        parser.error(f"--n-envs must be >= 1, got {args.n_envs}")
    if args.video and Path(args.video).suffix.lower() not in (".gif", ".mp4"):
        parser.error(f"--video must end in .gif or .mp4, got {args.video!r}")
    if args.frame_every is not None and args.frame_every < 1:
        parser.error(f"--frame-every must be >= 1, got {args.frame_every}")
    start = time.perf_counter()
    try:
        results = evaluate(args.policy, args.env_kwargs, args.episodes, args.seed, args.n_envs, args.algo,
                           args.env, progress=not args.no_progress)
    except (ValueError, FileNotFoundError) as exc:
        parser.exit(2, f"error: {exc}\n")
    summary = summarize(results)
    settings = {"env": args.env, "env_kwargs": args.env_kwargs, "episodes": args.episodes, "seed": args.seed,
                "wall_seconds": round(time.perf_counter() - start, 1)}
    kwargs = " ".join(f"{k}:{v}" for k, v in args.env_kwargs.items())
    print_table(summary, title=f"{args.env} {kwargs}".strip() + f": {args.episodes} episodes per policy, seeds "
                               f"{args.seed}..{args.seed + args.episodes - 1}")
    if args.output:
        for path in write_outputs(summary, results, args.output, settings):
            print(f"wrote {path}")
    if args.video:
        _, n = record_video(args.policy[0], args.video, args.env_kwargs, args.seed, args.algo, args.env,
                            frame_every=args.frame_every)
        print(f"wrote {args.video} ({n} frames)")
    return summary


if __name__ == "__main__":
    main()
