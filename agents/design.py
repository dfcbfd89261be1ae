"""``jenga-design``: does this arm build this tower, and with what margin? The report's question,
answered by the simulator.

For one arm (``--spec d2:0.22 d3:0.27 q3:-150,-15``, lengths in m and limits in degrees, over the
environment's default arm or the report's Table 2 arm, ``--arm table2``), the tower's placement
(``--tower X,Y``, its footprint's centre) and the feeder's (``--feeder X,Y``):

1. **reach**: each of the 54 slots, the feeder's pick pose (and its jitter's corners) and the home pose:
   reachable or not, the elbow branch, the smallest margin to a joint limit, the distance to the edge
   of the top-down workspace and the room to rise (:mod:`jenga_gym.feasibility`);
2. **load**: the static torque of every joint with a block in the cup at each slot, against the servo
   limits the simulation applies;
3. **the build**: the scripted expert builds the whole tower with that arm (``--builds N`` seeds, on Ray
   with ``--ray-address``): success, blocks placed, simulated seconds per block, wall time;
4. **a verdict**: builds or does not build, and the binding constraint.

``--sweep d2=0.15:0.30:7 d3=0.15:0.30:7`` (any two of d1..d5 and ``tower_distance``, the tower centre's
distance from the base along its bearing) makes a grid instead: each cell's smallest reach margin, whether
every pose is reachable, and (``--builds``, default 1 per reachable cell) whether the expert builds the
tower; a heatmap PNG and JSON. The report's arm is marked on the map.

Everything is written to ``--output`` (``assessment.json``, ``assessment.md``, ``reach.png``, or ``sweep.json``,
``sweep.md``, ``sweep.png``) and the table printed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from agents.distributed import RayConnectionError, TaskError, add_ray_argument, ray_map
from agents.io import atomic_write
from jenga_gym.extras import exits_on_missing_extra
from jenga_gym.feasibility import PoseLoad, PoseReach, load_table, reach_table
from jenga_gym.kinematics import JOINT_NAMES, ArmSpec
from jenga_gym.pace import pace_limit
from jenga_gym.sim.scene import FeederConfig
from jenga_gym.tower import TowerLayout

__all__ = ["Design", "parse_spec", "parse_sweep", "assess", "verdict", "sweep", "main"]

LENGTHS = ("d1", "d2", "d3", "d4", "d5")
SWEEPABLE = (*LENGTHS, "tower_distance")
GOOD_MARGIN = math.radians(5.0)  # a recommended arm keeps every joint this far inside its limits
REPORT_ARM = ArmSpec.table2()  # the report's own arm, marked on the map


@dataclasses.dataclass(frozen=True)
class Design:
    """An arm, a tower and a feeder: what one build is tried with."""

    arm: ArmSpec = ArmSpec()
    layout: TowerLayout = TowerLayout()
    feeder: FeederConfig = FeederConfig()

    def with_value(self, name: str, value: float) -> Design:
        """This design with one sweep parameter set (:data:`SWEEPABLE`)."""
        if name == "tower_distance":
            return dataclasses.replace(self, layout=tower_at_distance(self.layout, value))
        return dataclasses.replace(self, arm=dataclasses.replace(self.arm, **{name: value}))


def tower_at_distance(layout: TowerLayout, distance: float) -> TowerLayout:
    """The tower moved along its bearing from the base until its footprint's centre is ``distance`` (m) away."""
    if not (math.isfinite(distance) and distance > 0.0):
        raise ValueError(f"tower_distance must be a distance > 0 m, got {distance!r}")
    x, y = layout.center
    scale = distance / math.hypot(x, y)
    return dataclasses.replace(layout, center=(x * scale, y * scale))


# -- parsing (the edges: degrees in, radians inside) ------------------------------------------
def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{what} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{what} must be finite, got {text!r}")
    return value


def parse_spec(tokens: list[str], base: ArmSpec) -> ArmSpec:
    """``["d2:0.22", "q3:-150,-15"]`` over ``base``: lengths in m, a joint's limits as ``min,max`` in degrees."""
    changes: dict[str, object] = {}
    q_min, q_max = list(base.q_min), list(base.q_max)
    for token in tokens:
        name, sep, value = token.partition(":")
        if not sep:
            raise ValueError(f"--spec entries are NAME:VALUE (d2:0.22, q3:-150,-15), got {token!r}")
        if name in LENGTHS:
            changes[name] = _number(value, f"--spec {name}")
        elif name in JOINT_NAMES:
            parts = value.split(",")
            if len(parts) != 2:
                raise ValueError(f"--spec {name} takes its limits as MIN,MAX in degrees, got {value!r}")
            lo, hi = (_number(v, f"--spec {name}") for v in parts)
            if not lo < hi:
                raise ValueError(f"--spec {name}: the limits {lo:g},{hi:g} deg are reversed or empty (MIN < MAX)")
            i = JOINT_NAMES.index(name)
            q_min[i], q_max[i] = math.radians(lo), math.radians(hi)
        else:
            raise ValueError(f"--spec has no parameter {name!r}; it takes {', '.join(LENGTHS + JOINT_NAMES)}")
    return dataclasses.replace(base, q_min=tuple(q_min), q_max=tuple(q_max), **changes)


def parse_sweep(token: str) -> tuple[str, np.ndarray]:
    """``"d2=0.15:0.30:7"``: the parameter and its ``n`` evenly spaced values from ``start`` to ``stop``."""
    name, sep, spec = token.partition("=")
    if not sep or name not in SWEEPABLE:
        raise ValueError(f"--sweep entries are NAME=START:STOP:N with NAME one of {', '.join(SWEEPABLE)}, "
                         f"got {token!r}")
    parts = spec.split(":")
    if len(parts) != 3:
        raise ValueError(f"--sweep {name} takes START:STOP:N, got {spec!r}")
    start, stop = (_number(v, f"--sweep {name}") for v in parts[:2])
    n = _number(parts[2], f"--sweep {name} N")
    if not (n == int(n) and 2 <= n <= 50):
        raise ValueError(f"--sweep {name}: N must be an int in [2, 50], got {parts[2]!r}")
    if not (0.0 < start < stop):
        raise ValueError(f"--sweep {name}: START:STOP must be lengths with 0 < START < STOP m, got {start:g}:{stop:g}")
    return name, np.linspace(start, stop, int(n))


def _point(text: str, what: str) -> tuple[float, float]:
    parts = text.split(",")
    if len(parts) != 2:
        raise ValueError(f"{what} takes X,Y in m, got {text!r}")
    x, y = (_number(v, what) for v in parts)
    return (x, y)


# -- the build --------------------------------------------------------------------------------
def build_once(design: Design, seed: int) -> dict:
    """The scripted expert builds the whole tower once with ``design``'s arm: its outcome."""
    import gymnasium as gym

    import jenga_gym  # noqa: F401  (registers the environment)
    from agents.rollout import run_episode
    from agents.scripted import ScriptedExpert

    env = gym.make("JengaTower-v0", arm=design.arm, layout=design.layout, feeder=design.feeder,
                   blocks_per_episode=design.layout.n_blocks, start_layers=0)
    try:
        result = run_episode(ScriptedExpert.for_env(env.unwrapped), env, seed, None, name="scripted")
    finally:
        env.close()
    return {"seed": seed, "success": result.success, "blocks_placed": result.blocks_placed,
            "blocks": result.blocks_to_place, "collapsed": result.collapsed, "steps": result.steps,
            "sim_seconds_per_block": result.sim_time / max(result.blocks_placed, 1), "wall_seconds": result.wall_time}


def _build_task(item: tuple[Design, int]) -> dict:
    return build_once(*item)


def carry_rise(layout: TowerLayout) -> float:
    """How far above a slot's top face the expert carries the tool to bring a block over the tower (m)."""
    from agents.scripted import ExpertSettings

    return ExpertSettings().carry_clearance + layout.block.height


def _short_rise(reach: list[PoseReach], needed: float) -> str:
    """A note on the slots with less room to rise above them than the expert's carry needs, or ''."""
    short = [r for r in reach if r.name.startswith("slot") and r.reachable and r.rise < needed]
    if not short:
        return ""
    worst = min(short, key=lambda r: r.rise)
    return (f"; {len(short)} slot(s) with less room to rise than the expert's carry needs ({1000 * needed:.0f} mm): "
            f"{worst.name} {1000 * worst.rise:.0f} mm")


def verdict(reach: list[PoseReach], loads: list[PoseLoad], builds: list[dict],
            needed_rise: float) -> tuple[bool, str]:
    """Whether the design builds the tower, and a line saying why: the first thing that stops it, or the
    binding constraint (the smallest joint margin) when nothing does. Slots with less room to rise above
    them than ``needed_rise`` (the expert's carry height, m; :func:`carry_rise`) are named as the likely
    cause of a failed build, or as a warning when no build ran."""
    unreachable = [r for r in reach if not r.reachable]
    if unreachable:
        names = ", ".join(r.name for r in unreachable[:6]) + (" ..." if len(unreachable) > 6 else "")
        return False, (f"does not build: {len(unreachable)} pose(s) unreachable ({names}); "
                       f"{unreachable[0].name}: {unreachable[0].problem}")
    heavy = max(loads, key=lambda load: max(load.ratios), default=None)
    if heavy is not None and max(heavy.ratios) > 1.0:
        j = JOINT_NAMES.index(heavy.binding_joint)
        return False, (f"does not build: {heavy.binding_joint} needs {heavy.torques[j]:.2f} N m at {heavy.name}, "
                       f"over its servo's limit ({max(heavy.ratios):.2f}x)")
    tight = min(reach, key=lambda r: r.margin)
    binding = f"{tight.binding_joint} at {tight.name}, {math.degrees(tight.margin):.1f} deg from its limit"
    slot = min((r for r in reach if r.name.startswith("slot")), key=lambda r: r.margin, default=None)
    if slot is not None and slot is not tight:
        binding += f" (tightest slot: {slot.name}, {slot.binding_joint} {math.degrees(slot.margin):.1f} deg)"
    failed = [b for b in builds if not b["success"]]
    if failed:
        worst = min(failed, key=lambda b: b["blocks_placed"])
        return False, (f"does not build: the expert built {len(builds) - len(failed)} of {len(builds)} towers "
                       f"(seed {worst['seed']}: {worst['blocks_placed']}/{worst['blocks']} blocks"
                       f"{', collapsed' if worst['collapsed'] else ''}){_short_rise(reach, needed_rise)}; "
                       f"tightest joint: {binding}")
    if not builds:
        return True, (f"reaches and holds every pose (no build run); binding constraint: {binding}"
                      f"{_short_rise(reach, needed_rise)}")
    return True, f"builds: {len(builds)}/{len(builds)} towers by the expert; binding constraint: {binding}"


def assess(design: Design, builds: int = 2, seed: int = 0, ray_address: str | None = None,
           progress: bool = True) -> dict:
    """Reach, load, the expert's builds (only when every pose is reachable and held) and the verdict."""
    start = time.perf_counter()
    reach = reach_table(design.arm, design.layout, design.feeder)
    loads = load_table(design.arm, reach, design.layout)
    feasible = all(r.reachable for r in reach) and all(max(load.ratios) <= 1.0 for load in loads)
    done = []
    if feasible and builds > 0:
        done = ray_map(_build_task, [(design, seed + k) for k in range(builds)], ray_address, desc="builds",
                       progress=progress)
    ok, line = verdict(reach, loads, done, carry_rise(design.layout))
    pace = {}
    if all(r.reachable for r in reach):
        pace = {name: pace_limit(design.arm, design.layout, design.feeder, mode).as_dict()
                for name, mode in (("cartesian", "cartesian"), ("joint", "joint"), ("servos", None))}
    return {"design": _design_dict(design), "builds_tower": ok, "verdict": line,
            "reach": [r.as_dict() for r in reach], "load": [load.as_dict() for load in loads], "builds": done,
            "pace_limit": pace, "wall_seconds": time.perf_counter() - start}


def _design_dict(design: Design) -> dict:
    arm = design.arm
    return {"arm": {**{name: getattr(arm, name) for name in LENGTHS},
                    "q_min_deg": [math.degrees(v) for v in arm.q_min],
                    "q_max_deg": [math.degrees(v) for v in arm.q_max], "effort_limits": list(arm.effort_limits)},
            "tower_center": list(design.layout.center), "feeder": list(design.feeder.position)}


# -- the sweep --------------------------------------------------------------------------------
def _cell_reach(design: Design) -> dict:
    reach = reach_table(design.arm, design.layout, design.feeder)
    reachable = all(r.reachable for r in reach)
    margins = [r.margin for r in reach if r.reachable]
    worst = min((r for r in reach if r.reachable), key=lambda r: r.margin, default=None)
    rises = [r.rise for r in reach if r.name.startswith("slot") and r.reachable]
    return {"all_reachable": reachable, "unreachable": [r.name for r in reach if not r.reachable],
            "min_margin_deg": math.degrees(min(margins)) if margins and reachable else None,
            "min_rise_mm": 1000 * min(rises) if rises else None,
            "binding": f"{worst.binding_joint} at {worst.name}" if worst is not None and reachable else None}


def sweep(base: Design, axes: list[tuple[str, np.ndarray]], builds: int = 1, seed: int = 0,
          ray_address: str | None = None, progress: bool = True) -> dict:
    """The grid of two parameters: each cell's reach, and the expert's builds where every pose is reachable."""
    (name_x, xs), (name_y, ys) = axes
    start = time.perf_counter()
    cells, designs = [], []
    for y in ys:
        for x in xs:
            cell = {name_x: float(x), name_y: float(y)}
            try:
                design = base.with_value(name_x, float(x)).with_value(name_y, float(y))
            except ValueError as exc:  # a combination the arm's own checks refuse
                cells.append({**cell, "all_reachable": False, "unreachable": [], "error": str(exc), "builds": []})
                continue
            cells.append({**cell, **_cell_reach(design), "builds": []})
            designs.append((len(cells) - 1, design))
    tasks = [(index, design, seed + k) for index, design in designs if cells[index]["all_reachable"]
             for k in range(builds)]
    for (index, _, _), result in zip(tasks, ray_map(_build_task, [(d, s) for _, d, s in tasks], ray_address,
                                                    desc="builds", progress=progress), strict=True):
        cells[index]["builds"].append(result)
    for cell in cells:
        cell["built"] = bool(cell["builds"]) and all(b["success"] for b in cell["builds"])
    return {"base": _design_dict(base), "axes": [name_x, name_y], "values": [xs.tolist(), ys.tolist()],
            "builds_per_cell": builds, "cells": cells, "recommended": recommend(cells, (name_x, name_y), builds),
            "wall_seconds": time.perf_counter() - start}


def recommend(cells: list[dict], names: tuple[str, str], builds: int) -> dict | None:
    """The cell with the shortest links (the smallest sum of the swept lengths) among those whose expert
    built every tower (or, with no builds, that reach every pose) with every joint at least
    :data:`GOOD_MARGIN` inside its limits; of equal sums, the one with the larger margin."""
    good = [c for c in cells if c["all_reachable"] and (c["built"] if builds else True)
            and c["min_margin_deg"] is not None and c["min_margin_deg"] >= math.degrees(GOOD_MARGIN)]
    lengths = [n for n in names if n in LENGTHS] or list(names)
    return min(good, key=lambda c: (round(sum(c[n] for n in lengths), 9), -c["min_margin_deg"]), default=None)


# -- outputs ----------------------------------------------------------------------------------
def reach_markdown(result: dict) -> str:
    lines = [f"**{result['verdict']}**", "",
             "| pose | reachable | elbow | margin (deg) | binding | edge (mm) | rise (mm) | max torque / limit |",
             "|---|---|---|---|---|---|---|---|"]
    loads = {load["name"]: load for load in result["load"]}
    for r in result["reach"]:
        load = loads.get(r["name"])
        ratio = f"{max(load['ratios']):.3f} ({load['binding_joint']})" if load else "-"
        if r["reachable"]:
            lines.append(f"| {r['name']} | yes | {r['elbow']} | {math.degrees(r['margin']):.1f} | "
                         f"{r['binding_joint']} | {1000 * r['edge_distance']:.0f} | {1000 * r['rise']:.0f} | {ratio} |")
        else:
            lines.append(f"| {r['name']} | **no** | - | - | - | - | - | - |")
    pace = result.get("pace_limit")
    if pace:
        c, j, servo = pace["cartesian"], pace["joint"], pace["servos"]
        lines += ["", f"No build can be faster than {c['steps_per_block']:.1f} control steps per block in cartesian "
                  f"mode ({c['seconds_per_block']:.2f} s), {j['steps_per_block']:.1f} in joint mode "
                  f"({j['seconds_per_block']:.2f} s), {servo['steps_per_block']:.1f} on the servos' limits alone "
                  "(jenga_gym.pace: rest-to-rest moves, no obstacle)."]
    if result["builds"]:
        lines += ["", "| seed | built | blocks | sim s per block | wall s |", "|---|---|---|---|---|"]
        lines += [f"| {b['seed']} | {'yes' if b['success'] else 'no'} | {b['blocks_placed']}/{b['blocks']} | "
                  f"{b['sim_seconds_per_block']:.2f} | {b['wall_seconds']:.1f} |" for b in result["builds"]]
    return "\n".join(lines) + "\n"


def sweep_markdown(result: dict) -> str:
    name_x, name_y = result["axes"]
    xs, ys = result["values"]
    grid = {(c[name_x], c[name_y]): c for c in result["cells"]}
    lines = [f"{name_y} \\ {name_x} (m); each cell: the smallest joint margin (deg), then B if the expert built the "
             "tower, x if it did not, - if a pose is out of reach", "",
             "| | " + " | ".join(f"{x:.3f}" for x in xs) + " |", "|---|" + "---|" * len(xs)]
    for y in ys:
        row = []
        for x in xs:
            c = grid[(x, y)]
            if not c["all_reachable"]:
                row.append("-")
            else:
                mark = "B" if c["built"] else ("x" if c["builds"] else "")
                row.append(f"{c['min_margin_deg']:.1f} {mark}".strip())
        lines.append(f"| {y:.3f} | " + " | ".join(row) + " |")
    best = result["recommended"]
    lines += ["", f"Recommended (the shortest links that build with every joint {math.degrees(GOOD_MARGIN):g} deg "
              "inside its limits): " + (f"{name_x} = {best[name_x]:.3f} m, {name_y} = {best[name_y]:.3f} m "
                                 f"(margin {best['min_margin_deg']:.1f} deg, {best['binding']})" if best else "none"),
              f"Wall time: {result['wall_seconds']:.0f} s."]
    return "\n".join(lines) + "\n"


def plot_reach(result: dict, design: Design, path: Path) -> None:
    """The report's workspace plot with the slots on it, coloured by their smallest joint margin."""
    from matplotlib.figure import Figure

    from jenga_gym.plots import plot_workspace

    fig = plot_workspace(design.arm, design.layout, fig=Figure(figsize=(12, 6.5)))
    ax_top, ax_side = fig.axes[:2]
    reached = [r for r in result["reach"] if r["reachable"]]
    missed = [r for r in result["reach"] if not r["reachable"]]
    if reached:
        p = np.array([r["position"] for r in reached])
        margin = np.degrees([r["margin"] for r in reached])
        for ax, (u, v) in ((ax_top, (p[:, 0], p[:, 1])), (ax_side, (np.hypot(p[:, 0], p[:, 1]), p[:, 2]))):
            points = ax.scatter(u, v, c=margin, cmap="RdYlGn", vmin=0.0, vmax=30.0, s=14, zorder=6, edgecolors="k",
                                linewidths=0.3)
        fig.colorbar(points, ax=[ax_top, ax_side], shrink=0.6, label="smallest joint margin (deg)")
    for r in missed:
        x, y, z = r["position"]
        ax_top.plot(x, y, "kx", ms=7, mew=2, zorder=7)
        ax_side.plot(math.hypot(x, y), z, "kx", ms=7, mew=2, zorder=7)
    fig.suptitle(result["verdict"], fontsize=10)
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))


def plot_sweep(result: dict, path: Path) -> None:
    """The heatmap: smallest joint margin per cell, the builds marked, the report's arm starred."""
    from matplotlib.figure import Figure

    name_x, name_y = result["axes"]
    xs, ys = (np.array(v) for v in result["values"])
    grid = np.full((len(ys), len(xs)), np.nan)
    cells = {(c[name_x], c[name_y]): c for c in result["cells"]}
    fig = Figure(figsize=(7.5, 6))
    ax = fig.subplots()
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            c = cells[(float(x), float(y))]
            if c["all_reachable"]:
                grid[i, j] = c["min_margin_deg"]
                mark = "B" if c["built"] else ("x" if c["builds"] else "")
                ax.text(x, y, f"{c['min_margin_deg']:.0f}{mark}", ha="center", va="center", fontsize=8)
            else:
                ax.text(x, y, "-", ha="center", va="center", fontsize=9, color="0.4")
    dx, dy = (xs[1] - xs[0]), (ys[1] - ys[0])
    image = ax.imshow(grid, origin="lower", cmap="RdYlGn", vmin=0.0, vmax=30.0, aspect="auto",
                      extent=(xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2))
    fig.colorbar(image, ax=ax, label="smallest joint margin over the build's poses (deg)")
    marked = {name: getattr(REPORT_ARM, name) for name in (name_x, name_y) if name in LENGTHS}
    if len(marked) == 2:
        ax.plot(marked[name_x], marked[name_y], marker="o", ms=24, mfc="none", mec="k", mew=1.5, ls="",
                label="the report's arm")
    best = result["recommended"]
    if best:
        ax.plot(best[name_x], best[name_y], marker="s", ms=22, mfc="none", mec="b", mew=1.5, ls="", label="recommended")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    ax.set(xlabel=f"{name_x} (m)", ylabel=f"{name_y} (m)",
           title=f"Does the arm build the tower? (B: the expert built it, x: did not, -: out of reach; "
                 f"{result['builds_per_cell']} build(s) per cell)")
    ax.title.set_fontsize(8)
    fig.tight_layout()
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))


def _write_json(path: Path, data: dict) -> None:
    atomic_write(path, lambda tmp: tmp.write_text(json.dumps(data, indent=1)))


# -- the command ------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="jenga-design", description=__doc__.splitlines()[0].replace("``", ""),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--arm", choices=("default", "table2"), default="default",
                    help="the arm the --spec changes start from: the environment's (default) or the report's Table 2")
    ap.add_argument("--spec", nargs="*", default=[], metavar="NAME:VALUE",
                    help="arm parameters: d1..d5 in m (d2:0.22), joint limits q1..q5 as MIN,MAX in deg (q3:-150,-15)")
    ap.add_argument("--tower", help="the tower footprint's centre X,Y (m); default the environment's")
    ap.add_argument("--feeder", help="the feeder's block centre X,Y (m); default the environment's")
    ap.add_argument("--builds", type=int, default=None,
                    help="whole builds by the expert (default 2; 1 per reachable cell with --sweep; "
                         "0: reach and load only)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the first build")
    ap.add_argument("--sweep", nargs=2, metavar="NAME=START:STOP:N",
                    help=f"a grid of two parameters ({', '.join(SWEEPABLE)}), e.g. d2=0.15:0.30:7 d3=0.15:0.30:7")
    ap.add_argument("--output", type=Path, default=Path("out/design"), help="folder for the JSON, Markdown and PNG")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_ray_argument(ap, "the builds")
    return ap


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        base_arm = ArmSpec.table2() if args.arm == "table2" else ArmSpec()
        arm = parse_spec(args.spec, base_arm)
        layout = TowerLayout(center=_point(args.tower, "--tower")) if args.tower else TowerLayout()
        feeder = FeederConfig(position=_point(args.feeder, "--feeder")) if args.feeder else FeederConfig()
        axes = [parse_sweep(token) for token in args.sweep] if args.sweep else None
        if axes and axes[0][0] == axes[1][0]:
            raise ValueError(f"--sweep needs two different parameters, got {axes[0][0]} twice")
        builds = args.builds if args.builds is not None else (1 if axes else 2)
        if not 0 <= builds <= 100:
            raise ValueError(f"--builds must be in [0, 100], got {builds}")
    except ValueError as exc:
        ap.error(str(exc))
    design = Design(arm, layout, feeder)
    args.output.mkdir(parents=True, exist_ok=True)
    try:
        if axes:
            result = sweep(design, axes, builds, args.seed, args.ray_address, not args.no_progress)
            text = sweep_markdown(result)
            _write_json(args.output / "sweep.json", result)
            atomic_write(args.output / "sweep.md", lambda tmp: tmp.write_text(text))
            plot_sweep(result, args.output / "sweep.png")
            written = ("sweep.json", "sweep.md", "sweep.png")
        else:
            result = assess(design, builds, args.seed, args.ray_address, not args.no_progress)
            text = reach_markdown(result)
            _write_json(args.output / "assessment.json", result)
            atomic_write(args.output / "assessment.md", lambda tmp: tmp.write_text(text))
            plot_reach(result, design, args.output / "reach.png")
            written = ("assessment.json", "assessment.md", "reach.png")
    except (RayConnectionError, TaskError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(text)
    for name in written:
        print(f"wrote {args.output / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
