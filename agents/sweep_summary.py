"""The summary of a sweep across seeds: ``sweep_summary.{json,md,png}`` in its folder.

Per seed: the closing comparison's per-block success (and that of its episodes that end the tower with the
stand test, where it had any), the last periodic evaluation, and the wall time. Across the seeds of each algorithm: the
interquartile mean and the mean, each with a 95% stratified-bootstrap confidence interval (``rliable``;
with one task, a bootstrap over seeds); with fewer than four seeds the IQM trims nothing and equals the
mean. The figure: the periodic evaluation of every seed, their mean and a 95% bootstrap interval of that
mean over seeds at each evaluation step, beside each seed's closing success with both aggregates.
(``python -m agents.sweep --summarize-only -f DIR`` writes it alone.)
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.io import atomic_write
from agents.runs import (
    COMPARISON,
    CONFIG,
    SWEEP_TIMING,
    TIMING,
    read_block_outcomes,
    read_episode_steps,
    read_evaluations,
    read_yaml,
    steps_done,
)
from agents.stats import DEFAULT_REPS, cover_common_steps, seed_curve_band, seed_interval_estimates, wilson_interval

__all__ = ["SUMMARY", "collect_runs", "summarize_sweep"]

SUMMARY = "sweep_summary"  # the stem of the summary's files


def _closing(folder: Path) -> dict[str, Any] | None:
    """The learned policy's row of the closing comparison (``comparison/results.json``), with the expert's rate."""
    path = folder / COMPARISON / "results.json"
    if not path.is_file():
        return None
    summary = json.loads(path.read_text()).get("summary", {})
    learned = [k for k in summary if k not in ("scripted", "random")]
    if not learned:
        return None
    row = summary[learned[0]]
    expert = summary.get("scripted", {})
    return {"episodes": row.get("episodes"), "block_success": row.get("block_success"),
            "block_success_ci95": row.get("block_success_ci95"), "tower_episodes": row.get("tower_episodes", 0),
            "tower_success": row.get("tower_success"), "tower_success_ci95": row.get("tower_success_ci95"),
            "expert_block_success": expert.get("block_success")}


def _evaluations(folder: Path) -> tuple[np.ndarray, np.ndarray, str] | None:
    """(timesteps (n,), success rate (n,) over the episodes of each evaluation, the track), or None: the
    single-block track, else (a run with ``eval_episodes: 0``) the chained one's complete episodes."""
    for track in ("single", "chain"):
        steps, successes = read_evaluations(folder, track)
        if steps and np.size(successes):
            rates = np.asarray(successes, dtype=float).reshape(len(steps), -1).mean(axis=1)
            return np.asarray(steps, dtype=int), rates, track
    return None


def _towers(folder: Path, which: int) -> dict[str, Any] | None:
    """The whole builds of the ``which``-th periodic evaluation that had them (``chain_eval``; -1: the last, 0: the
    first, the clone's in a run that starts from one), or None."""
    steps, successes = read_evaluations(folder, "tower")
    if not steps:
        return None
    builds, blocks = successes[which], read_block_outcomes(folder, "tower")[which]
    towers = {"timesteps": int(steps[which]), "builds": len(builds), "complete": int(sum(builds)),
              "success": float(np.mean(builds)), "block_rate": float(np.mean(blocks)), "steps_per_block": None}
    episode_steps = read_episode_steps(folder, "tower")
    if len(episode_steps) == len(steps):  # recorded since 2026-12-18: the pace of the complete builds
        complete = [n for n, built in zip(episode_steps[which], builds, strict=True) if built]
        if complete:
            towers["steps_per_block"] = float(np.sum(complete)) / (len(complete) * (len(blocks) // len(builds)))
    return towers


def collect_runs(log_folder: str | Path) -> list[dict[str, Any]]:
    """Every run folder ``<log_folder>/<algo>/<env>_<n>/`` with a ``config.yml``, as a record: ``algo``, ``env``,
    ``seed``, ``run``, ``steps``, ``target_steps``, ``closing`` (:func:`_closing`), ``last_eval`` (the last
    periodic evaluation), ``last_towers`` (:func:`_last_towers`), ``wall_seconds`` (every session the sweep ran,
    else ``timing.yml``'s last session; ``wall_source`` says which) and ``curve`` (timesteps, success rates)."""
    root = Path(log_folder)
    records = []
    for config_path in sorted(root.glob(f"*/*/{CONFIG}")):
        folder = config_path.parent
        if not folder.name.rsplit("_", 1)[-1].isdigit():
            continue  # e.g. <run>.abandoned-1
        config = read_yaml(config_path)
        curve = _evaluations(folder)
        sweep_wall = read_yaml(folder / SWEEP_TIMING).get("wall_seconds")
        session_wall = read_yaml(folder / TIMING).get("wall_seconds_this_session")
        records.append({
            "algo": config.get("algo", folder.parent.name), "env": config.get("env", folder.name.rsplit("_", 1)[0]),
            "seed": config.get("seed"), "run": str(folder.relative_to(root)), "steps": steps_done(folder),
            "target_steps": config.get("n_timesteps"), "closing": _closing(folder),
            "last_eval": None if curve is None else {"timesteps": int(curve[0][-1]), "success": float(curve[1][-1]),
                                                     "track": curve[2]},
            "first_towers": _towers(folder, 0),
            "last_towers": _towers(folder, -1),
            "wall_seconds": sweep_wall if sweep_wall is not None else session_wall,
            "wall_source": "sweep sessions" if sweep_wall is not None else
            ("last session (timing.yml)" if session_wall is not None else None),
            "curve": None if curve is None else (curve[0].tolist(), curve[1].tolist()),
        })
    return records


_METRICS = (("closing_block_success", "closing comparison, per-block success"),
            ("closing_tower_success", "closing comparison, its episodes that end the tower"),
            ("last_eval_success", "last periodic evaluation"),
            ("first_tower_success", "first periodic evaluation (the run's start, e.g. its clone), whole tower"),
            ("last_tower_success", "last periodic evaluation, whole tower"),
            ("last_tower_blocks", "last periodic evaluation, blocks placed in whole builds"))


def _metric_values(runs: list[dict]) -> dict[str, list[float]]:
    values: dict[str, list[float]] = {key: [] for key, _ in _METRICS}
    for r in runs:
        closing = r["closing"]
        if closing and closing["block_success"] is not None:
            values["closing_block_success"].append(float(closing["block_success"]))
        if closing and closing.get("tower_episodes") and closing["tower_success"] is not None:
            values["closing_tower_success"].append(float(closing["tower_success"]))
        if r["last_eval"]:
            values["last_eval_success"].append(r["last_eval"]["success"])
        if r["first_towers"] and r["first_towers"]["timesteps"] != r["last_towers"]["timesteps"]:
            values["first_tower_success"].append(r["first_towers"]["success"])  # only where the run went on
        if r["last_towers"]:
            values["last_tower_success"].append(r["last_towers"]["success"])
            values["last_tower_blocks"].append(r["last_towers"]["block_rate"])
    return values


def summarize_sweep(log_folder: str | Path, reps: int = DEFAULT_REPS, seed: int = 0) -> dict[str, Any]:
    """The summary across seeds of every run in ``log_folder`` (module docstring), written to
    ``sweep_summary.json``, ``.md`` and ``.png`` there.

    :param reps: bootstrap resamples of each interval
    :param seed: of the bootstrap
    :return: what ``sweep_summary.json`` holds
    :raise FileNotFoundError: no run folder in ``log_folder``
    """
    if reps < 1:
        raise ValueError(f"reps must be >= 1, got {reps}")
    root = Path(log_folder)
    runs = collect_runs(root)
    if not runs:
        raise FileNotFoundError(f"no run folders (<algo>/<env>_<n>/config.yml) in {str(root)!r}")
    envs = sorted({r["env"] for r in runs})
    groups: dict[str, list[dict]] = {}
    for r in sorted(runs, key=lambda r: (r["algo"], r["env"], r["seed"] if r["seed"] is not None else -1)):
        label = r["algo"].upper() if len(envs) == 1 else f"{r['algo'].upper()} {r['env']}"
        groups.setdefault(label, []).append(r)
    aggregates, bands = {}, {}
    for label, members in groups.items():
        values = _metric_values(members)
        aggregates[label] = {key: seed_interval_estimates(v, reps, seed) for key, v in values.items() if v}
        walls = [float(m["wall_seconds"]) for m in members if m["wall_seconds"] is not None]
        if walls:
            aggregates[label]["wall_seconds"] = {"n": len(walls), "mean": float(np.mean(walls)),
                                                 "min": min(walls), "max": max(walls)}
        curves = [m["curve"] for m in members if m["curve"]]
        if curves and cover_common_steps(curves):  # else (runs each evaluated once, at its own steps) no band
            bands[label] = seed_curve_band(curves, reps, seed)
    payload = {"log_folder": str(root), "reps": reps, "bootstrap_seed": seed,
               "interval": "95% percentile stratified bootstrap (rliable.library.get_interval_estimates) over seeds",
               "runs": [{k: v for k, v in r.items() if k != "curve"} for r in runs], "aggregates": aggregates,
               "curves": bands}
    atomic_write(root / f"{SUMMARY}.json", lambda tmp: tmp.write_text(json.dumps(payload, indent=2)))
    markdown = _markdown(groups, aggregates, reps)
    atomic_write(root / f"{SUMMARY}.md", lambda tmp: tmp.write_text(markdown))
    fig = _figure(groups, aggregates, bands, envs)
    atomic_write(root / f"{SUMMARY}.png", lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    return payload


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{value:.1%}"


def _with_ci(value: float | None, ci: Sequence[float] | None) -> str:
    if value is None:
        return "-"
    return _pct(value) if not ci else f"{value:.1%} [{ci[0]:.1%}, {ci[1]:.1%}]"


def _builds(towers: dict | None, suffix: str = "") -> str:
    """An evaluation's whole builds: complete/N with a Wilson CI, and the share of blocks placed."""
    if not towers:
        return "-"
    ci = wilson_interval(towers["complete"], towers["builds"])
    pace = "" if towers.get("steps_per_block") is None else f", {towers['steps_per_block']:.0f} steps per block built"
    return (f"{towers['complete']}/{towers['builds']} complete {_with_ci(towers['success'], ci)}, "
            f"{towers['block_rate']:.1%} of blocks{pace}" + suffix.format(**towers))


def _markdown(groups: dict[str, list[dict]], aggregates: dict, reps: int) -> str:
    lines = ["# Sweep summary", "", "## Per seed", "",
             "| algo | seed | run | steps | closing per-block success [95% CI] | its episodes that end the tower | "
             "last periodic eval | its whole builds | first eval's whole builds | wall time |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for label, members in groups.items():
        for r in members:
            c = r["closing"] or {}
            tower = "-" if not c.get("tower_episodes") else \
                f"{_with_ci(c.get('tower_success'), c.get('tower_success_ci95'))} of {c['tower_episodes']}"
            closing = "-" if not c else f"{_with_ci(c['block_success'], c['block_success_ci95'])} of {c['episodes']}"
            last = "-" if not r["last_eval"] else f"{r['last_eval']['success']:.1%} at {r['last_eval']['timesteps']}"
            if r["last_eval"] and r["last_eval"].get("track") == "chain":
                last += " (chained episodes complete)"
            towers, first = _builds(r["last_towers"]), _builds(r["first_towers"], " at {timesteps}")
            wall = "-" if r["wall_seconds"] is None else f"{float(r['wall_seconds']) / 60:.1f} min"
            # n_timesteps 0: a clone, or DAgger rounds whose learner steps are not planned
            steps = f"{r['steps']}/{r['target_steps']}" if r["target_steps"] else str(r["steps"])
            lines.append(f"| {label} | {r['seed']} | `{r['run']}` | {steps} | {closing} | {tower} | {last} | {towers} "
                         f"| {first} | {wall} |")
    lines += ["", f"## Across seeds (95% stratified-bootstrap CIs, rliable, {reps} resamples)", "",
              "| algo | score | seeds | IQM [95% CI] | mean [95% CI] |", "|---|---|---|---|---|"]
    for label, agg in aggregates.items():
        for key, title in _METRICS:
            if key in agg:
                a = agg[key]
                lines.append(f"| {label} | {title} | {a['n']} | {_with_ci(a['iqm'], a['iqm_ci95'])} | "
                             f"{_with_ci(a['mean'], a['mean_ci95'])} |")
        if "wall_seconds" in agg:
            w = agg["wall_seconds"]
            lines.append(f"| {label} | wall time per run | {w['n']} | - | {w['mean'] / 60:.1f} min "
                         f"({w['min'] / 60:.1f}-{w['max'] / 60:.1f}) |")
    lines += ["", "The IQM is the mean of the middle 50% of seeds; with fewer than four seeds it trims none and "
              "equals the mean.", ""]
    return "\n".join(lines)


_FIGURE_SCORES = {"closing_block_success": "single block\n(closing)", "last_eval_success": "single block\n(last eval)",
                  "first_tower_success": "whole tower\n(first eval)", "last_tower_success": "whole tower\n(last eval)"}


def _figure_scores(scores: dict[str, list[float]]) -> list[str]:
    """The scores a group shows per seed: its single-block success (the closing comparison's, else the last
    periodic evaluation's) and, where it built towers in its periodic evaluation, the whole tower's."""
    keys = ["closing_block_success" if scores["closing_block_success"] else "last_eval_success"]
    return keys + [key for key in ("first_tower_success", "last_tower_success") if scores[key]]


def _figure(groups: dict[str, list[dict]], aggregates: dict, bands: dict, envs: list[str]):
    from matplotlib.figure import Figure  # matplotlib only when the summary's figure is drawn

    # Runs with one evaluation each (clones, n_timesteps 0) have no curve to draw: the scores alone.
    with_curves = any(len(b["timesteps"]) > 1 for b in bands.values())
    fig = Figure(figsize=(11, 4.2) if with_curves else (6, 4.2))
    if with_curves:
        curves_ax, final_ax = fig.subplots(1, 2, gridspec_kw={"width_ratios": [2.2, 1]})
    else:
        curves_ax, final_ax = None, fig.subplots()
    colours = [f"C{i}" for i in range(10)]
    ticks: list[tuple[float, str]] = []
    for i, (label, members) in enumerate(groups.items()):
        colour = colours[i % len(colours)]
        if curves_ax is not None:
            for m in members:
                if m["curve"]:
                    curves_ax.plot(*m["curve"], color=colour, lw=0.8, alpha=0.35)
            if label in bands:
                b = bands[label]
                curves_ax.plot(b["timesteps"], b["mean"], color=colour, lw=2, marker="o", ms=3,
                               label=f"{label}: mean of {b['seeds']} seeds")
                curves_ax.fill_between(b["timesteps"], b["ci95_low"], b["ci95_high"], color=colour, alpha=0.2)
        scores = _metric_values(members)
        for key in _figure_scores(scores):
            x = len(ticks)
            ticks.append((x, f"{label}\n{_FIGURE_SCORES[key]}"))
            jitter = np.linspace(-0.12, 0.12, max(len(scores[key]), 1))
            final_ax.scatter(x + jitter[: len(scores[key])], scores[key], color=colour, s=18, alpha=0.8, zorder=3)
            agg = aggregates[label].get(key)
            if agg:
                for offset, name, marker in ((-0.25, "iqm", "s"), (0.25, "mean", "D")):
                    lo, hi = agg[f"{name}_ci95"]
                    final_ax.errorbar(x + offset, agg[name], yerr=[[agg[name] - lo], [hi - agg[name]]],
                                      color=colour, marker=marker, ms=5, capsize=3)
    if curves_ax is not None:
        curves_ax.plot([], [], color="grey", lw=6, alpha=0.3, label="band: 95% bootstrap CI of the mean over seeds")
        curves_ax.plot([], [], color="grey", lw=0.8, alpha=0.5, label="thin: one seed each")
        curves_ax.set_xlabel("training steps")
        curves_ax.set_ylabel("success rate (periodic evaluation)")
        curves_ax.set_ylim(-0.02, 1.02)
        curves_ax.grid(alpha=0.3)
        curves_ax.legend(fontsize=7, loc="lower right")
        curves_ax.set_title(f"{', '.join(envs)}: learning curves across seeds", fontsize=10)
    final_ax.set_xticks([x for x, _ in ticks], [t for _, t in ticks], fontsize=8)
    final_ax.set_xlim(-0.6, len(ticks) - 0.4)
    final_ax.set_ylim(-0.02, 1.02)
    final_ax.grid(alpha=0.3, axis="y")
    final_ax.set_ylabel("success per seed (dots)")
    title = "IQM (square), mean (diamond), 95% CIs"
    final_ax.set_title(title if with_curves else f"{', '.join(envs)}: {title}", fontsize=10)
    fig.tight_layout()
    return fig
