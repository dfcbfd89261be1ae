"""Profile: where an env step of JengaTower-v0 spends its time, beside panda-gym's PandaPickAndPlace-v3.

``python bench/profile_step.py [--steps N] [--seed S] [--workloads random,expert,build] [--full-build]
[--build-seed B] [--resets R] [--skip-panda] [--cprofile K]``

Nothing in the package is edited: the methods of the sim and env classes are wrapped from the
outside with ``time.perf_counter`` timers (exclusive times: a wrapped method's own time, its wrapped
callees counted in their own groups), and restored afterwards. Each workload first runs
uninstrumented, then instrumented from the same seed (the episodes are the same: the wrappers
change no state), so the instrumentation's own cost shows as the gap between the two rates.

Workloads (cartesian action mode):

``random``  the single-block task (``start_layers="random"``) with seeded random actions, N steps,
            resets as episodes end;
``expert``  the same task driven by :class:`agents.scripted.ScriptedExpert`, N steps;
``build``   one expert episode placing blocks 40-54 on a 13-layer tower (``blocks_per_episode=15,
            start_layers=13``), ending with the 2 s stand test of the finished tower; with
            ``--full-build`` the whole 54-block build from an empty table instead (1-2 min wall);
``panda``   PandaPickAndPlace-v3 (``control_type="ee"``, random actions, N steps), split into its
            physics (``PyBullet.step``, 20 stepSimulation calls) and everything else: the baseline
            of the speed aims, measured in the same run.

Physics time (``World.step``, one ``stepSimulation``) is split by the scene's state at the step:
block held in free air (reduced solver iterations), held near another body (full iterations), not
held, the tower settling after a release (every block dynamic), the stand test, and the settling
inside ``reset``; a held block near another body is labelled "near blocks" or "near the table only",
a free cup "top layers awake / asleep" (whether any dynamic tower block moves at the control step's
start: Bullet zeroes a sleeping body's velocity).

Rates: "with resets" counts the wall time of the loop except the policy; "env.step alone" only the
time inside ``env.step`` (the 2026-12-15 figure of docs/benchmarks.md). Each workload's ratio is against panda's
rate (random actions, resets included) measured just before and just after it, averaged, so that load
drift hits both sides alike; absolute rates drift with load, and this is a profile, not the benchmark
(``bench/env_speed.py`` is). The reset alone is timed R times on the expert's environment.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import cProfile
import hashlib
import os
import platform
import pstats
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing
sys.path.insert(0, str(Path(__file__).resolve().parent))

try:  # the shared helpers of the other benchmarks (bench/env_speed.py)
    from env_speed import machine_info, quiet_stdout
except ImportError:  # pragma: no cover - a bench module moved: fall back to the bare minimum
    quiet_stdout = contextlib.nullcontext

    def machine_info() -> str:
        return f"python {platform.python_version()} | {platform.machine()} {platform.system()} | {os.cpu_count()} cores"

with quiet_stdout():
    import gymnasium as gym
    import numpy as np
    import pybullet as p

    import jenga_gym  # noqa: F401  (registers JengaTower-v0)
    from agents.scripted import ScriptedExpert
    from jenga_gym.envs import controllers, jenga_tower, observation, placement
    from jenga_gym.sim import arm, blocks, scene, suction, world

    try:
        import panda_gym  # noqa: F401  (registers the Panda envs)
        from panda_gym.pybullet import PyBullet as PandaSim
    except ImportError:
        panda_gym = PandaSim = None

clock = time.perf_counter

# (owner, method, group) of every wrapped method. A method missing from the package (renamed by
# a refactoring) is reported and skipped, not an error: the rest of the profile still holds.
PHYSICS = "physics"
TARGETS: tuple[tuple[Any, str, str], ...] = (
    (arm.Arm, "command", "servo commands (setJointMotorControlArray)"),
    (arm.Arm, "plan_substeps", "setpoint planning"),
    (arm.Arm, "joint_state", "state reads (joints, tool, block poses, velocities)"),
    (arm.Arm, "tool_pose", "state reads (joints, tool, block poses, velocities)"),
    (arm.Arm, "load", "reset: load the arm URDF"),
    (arm.Arm, "reset", "arm joint reset"),
    (arm.Arm, "hold", "arm joint reset"),
    (blocks.Blocks, "poses", "state reads (joints, tool, block poses, velocities)"),
    (blocks.Blocks, "velocities", "state reads (joints, tool, block poses, velocities)"),
    (blocks.Blocks, "spawn", "block spawn (createMultiBody, changeDynamics)"),
    (blocks.Blocks, "spawn_many", "block spawn (createMultiBody, changeDynamics)"),
    (blocks.Blocks, "remove_all", "reset: remove the blocks (kept world)"),
    (blocks.Blocks, "sleep", "sleep / wake resting blocks (changeDynamics)"),
    (blocks.Blocks, "wake", "sleep / wake resting blocks (changeDynamics)"),
    (blocks.Blocks, "freeze", "freeze / wake the tower (changeDynamics)"),
    (blocks.Blocks, "unfreeze_all", "freeze / wake the tower (changeDynamics)"),
    (suction.Suction, "touched_block", "suction: contact check per substep (getContactPoints)"),
    (suction.Suction, "attach", "suction: attach / release"),
    (suction.Suction, "set", "suction: attach / release"),
    (suction.Suction, "set_cup_collision", "suction: cup contact on / off (collision filter pair)"),
    (world.World, "reset", "reset: resetSimulation + table"),
    (world.World, "restart", "reset: kept world's clock and solver"),
    (world.World, "bodies_near", "free-air check (AABB overlap) + solver iterations"),
    (world.World, "set_solver_iterations", "free-air check (AABB overlap) + solver iterations"),
    (scene.JengaScene, "step", "scene.step own code (substep loop)"),
    (scene.JengaScene, "reset", "reset: scene own code"),
    (scene.JengaScene, "present_block", "feeder: next block"),
    (scene.JengaScene, "_choose_solver_iterations", "free-air check (AABB overlap) + solver iterations"),
    (scene.JengaScene, "all_at_rest", "rest check (every block's velocity)"),
    (scene.JengaScene, "_freeze_settled", "freeze / wake the tower (changeDynamics)"),
    (scene.JengaScene, "_wake_tower", "freeze / wake the tower (changeDynamics)"),
    (scene.JengaScene, "_sleep_resting", "sleep / wake resting blocks (changeDynamics)"),
    (scene.JengaScene, "stand", "stand test own code"),
    (jenga_tower.JengaTowerEnv, "step", "env.step own code (checks, clip, bookkeeping)"),
    (jenga_tower.JengaTowerEnv, "reset", "reset: env own code"),
    (jenga_tower.JengaTowerEnv, "_start_block", "feeder: next block"),
    (scene.JengaScene, "read", "state reads (joints, tool, block poses, velocities)"),
    (placement.PlacementTask, "judge", "judging (placement, drift), reward, info"),
    (placement.PlacementTask, "reward_terms", "judging (placement, drift), reward, info"),
    (jenga_tower.JengaTowerEnv, "_info", "judging (placement, drift), reward, info"),
    (jenga_tower.JengaTowerEnv, "_stand_test", "stand test own code"),
    (controllers.CartesianController, "joint_goal", "IK + action mapping"),
    (controllers.JointController, "joint_goal", "IK + action mapping"),
    (controllers.GoalPose, "__call__", "forward kinematics of the joint goal"),
    (jenga_tower.JengaTowerEnv, "_observation", "observation building"),
    (observation.ObservationBuilder, "build", "observation building"),
)
WRAPPERS = "gymnasium wrappers (checker, order enforcing)"
LABELS = "(the profiler's own state labels, not in the env)"
NEAR_MARGIN = 0.02  # m: the scene's free-air margin, for the "near blocks / the table only" label


class Profiler:
    """Exclusive wall time per (context, group), context being "step", "reset" or "policy"."""

    def __init__(self) -> None:
        self.time: dict[tuple[str, str], float] = collections.defaultdict(float)
        self.calls: dict[tuple[str, str], int] = collections.defaultdict(int)
        self.physics_blocks: dict[str, int] = collections.defaultdict(int)  # sum of dynamic blocks per label
        self._stack: list[list] = []  # [group, time of wrapped callees]
        self._saved: list[tuple[Any, str, Any]] = []
        self.missing: list[str] = []
        self.context = "step"
        self.scene: scene.JengaScene | None = None
        self.tower_awake = False
        self.near_blocks = False

    def timed(self, group: str | Callable[[], str], fn: Callable, *args, **kwargs):
        """Call ``fn`` and charge its exclusive time to ``group`` (a name, or a function naming it)."""
        stack = self._stack
        if callable(group):  # the labelling is the profiler's cost: charged to its own row, not the caller
            t_label = clock()
            label = group()
            spent = clock() - t_label
            self.time[(self.context, LABELS)] += spent
            if stack:
                stack[-1][1] += spent
        else:
            label = group
        frame = [label, 0.0]
        stack.append(frame)
        t0 = clock()
        try:
            return fn(*args, **kwargs)
        finally:
            elapsed = clock() - t0
            stack.pop()
            key = (self.context, label)
            self.time[key] += elapsed - frame[1]
            self.calls[key] += 1
            if stack:
                stack[-1][1] += elapsed

    def in_group(self, group: str) -> bool:
        return any(frame[0] == group for frame in self._stack)

    def snapshot(self) -> None:
        """Once per control step, before it: which tower blocks are awake and what is near the held
        block (labels only; its cost is shown as its own row and charged to nothing else)."""
        try:
            self._snapshot()
        except AttributeError:  # the scene's attributes were renamed: labels fall back, timings still hold
            self.tower_awake = self.near_blocks = False

    def _snapshot(self) -> None:
        sc = self.scene
        if sc is None:
            return
        c = sc.world.client
        bodies = sc.blocks.bodies
        # Bullet zeroes the velocity of a body it puts to sleep: a moving or resting-but-awake block
        # has a nonzero one.
        self.tower_awake = any(
            any(p.getBaseVelocity(bodies[i], physicsClientId=c)[0])
            for i in sc.tower_blocks if i < len(bodies) and i not in sc.blocks.frozen and i != sc.suction.held)
        self.near_blocks = False
        if sc.suction.held is not None:
            held = bodies[sc.suction.held]
            lo, hi = p.getAABB(held, physicsClientId=c)
            found = p.getOverlappingObjects([v - NEAR_MARGIN for v in lo], [v + NEAR_MARGIN for v in hi],
                                            physicsClientId=c) or ()
            self.near_blocks = any(o not in (held, sc.arm.body, sc.world.table) for o, _ in found)

    def physics_label(self) -> str:
        """The scene's state at this physics step."""
        try:
            return self._physics_label()
        except AttributeError:  # renamed scene attributes
            return f"{PHYSICS}: (state unknown)"

    def _physics_label(self) -> str:
        sc = self.scene
        if sc is None:
            return f"{PHYSICS}: (no scene)"
        n_dynamic = len(sc.blocks.bodies) - len(sc.blocks.frozen)
        if self.context != "step" or self.in_group("reset: scene own code"):
            label = f"{PHYSICS}: reset settling"
        elif self.in_group("stand test own code"):
            label = f"{PHYSICS}: stand test (every block dynamic)"
        elif getattr(sc, "settling", False):
            label = f"{PHYSICS}: settling after a release (tower awake)"
        elif sc.suction.held is not None:
            iterations = getattr(sc.world, "_solver_iterations", None)
            full = sc.physics.solver_iterations
            if iterations is not None and iterations < full:
                label = f"{PHYSICS}: held, free air ({iterations} it)"
            else:
                label = f"{PHYSICS}: held, near {'blocks' if self.near_blocks else 'the table only'} ({full} it)"
        else:
            label = f"{PHYSICS}: not held, top layers {'awake' if self.tower_awake else 'asleep'}"
        self.physics_blocks[label] += n_dynamic
        return label

    def wrap(self, owner: Any, name: str, group: str | Callable[[], str]) -> None:
        original = owner.__dict__.get(name)
        if original is None:
            self.missing.append(f"{owner.__name__}.{name}")
            return
        profiler = self

        def wrapper(*args, **kwargs):
            return profiler.timed(group, original, *args, **kwargs)

        wrapper.__wrapped__ = original
        setattr(owner, name, wrapper)
        self._saved.append((owner, name, original))

    def install(self) -> None:
        for owner, name, group in TARGETS:
            self.wrap(owner, name, group)
        self.wrap(world.World, "step", self.physics_label)
        scene_step = scene.JengaScene.__dict__.get("step")
        if scene_step is not None:  # the snapshot for the labels, timed as its own row
            timed_step = scene_step
            profiler = self

            def step_with_snapshot(*args, **kwargs):
                profiler.timed(LABELS, profiler.snapshot)
                return timed_step(*args, **kwargs)

            scene.JengaScene.step = step_with_snapshot
            self._saved.append((scene.JengaScene, "step", scene_step))

    def uninstall(self) -> None:
        for owner, name, original in reversed(self._saved):
            setattr(owner, name, original)
        self._saved.clear()


def wrapper_cost(n: int = 200_000) -> float:
    """Seconds one wrapped call adds (two clock reads, the stack and the dictionaries)."""
    prof = Profiler()

    def noop():
        return None

    t0 = clock()
    for _ in range(n):
        noop()
    bare = clock() - t0
    t0 = clock()
    for _ in range(n):
        prof.timed("x", noop)
    return max(0.0, (clock() - t0 - bare) / n)


# -- the workloads ----------------------------------------------------------------------------
class Run:
    """Timings of one pass of a workload."""

    def __init__(self) -> None:
        self.steps = 0
        self.episodes = 0
        self.successes = 0
        self.resets = 0
        self.t_step = 0.0  # inside env.step
        self.t_reset = 0.0
        self.t_policy = 0.0
        self.t_loop = 0.0
        self.sim_time = 0.0
        self.info: dict[str, Any] = {}
        self.digest = hashlib.sha1()  # of the observation at every episode end: same episodes, same digest

    @property
    def step_rate(self) -> float:
        return self.steps / self.t_step

    @property
    def loop_rate(self) -> float:
        return self.steps / (self.t_loop - self.t_policy)


def drive(env: gym.Env, policy: str, steps: int | None, seed: int, prof: Profiler | None) -> Run:
    """Run ``steps`` env steps (resetting as episodes end), or one episode when ``steps`` is None."""
    expert = ScriptedExpert("cartesian") if policy == "expert" else None
    env.action_space.seed(seed)
    run = Run()

    def call(context: str, group: str, fn, *args, **kwargs):
        if prof is None:
            return fn(*args, **kwargs)
        prof.context = context
        return prof.timed(group, fn, *args, **kwargs)

    obs, info = call("setup", "first reset", env.reset, seed=seed)  # outside the clock and the tables
    sim0 = info.get("sim_time", 0.0)
    t_start = clock()
    while steps is None or run.steps < steps:
        t0 = clock()
        action = call("policy", "policy", expert.predict, obs)[0] if expert else env.action_space.sample()
        t1 = clock()
        obs, _, terminated, truncated, info = call("step", WRAPPERS, env.step, action)
        t2 = clock()
        run.t_policy += t1 - t0
        run.t_step += t2 - t1
        run.steps += 1
        if terminated or truncated:
            run.digest.update(np.asarray(obs["observation"]).tobytes())
            run.episodes += 1
            run.successes += bool(info.get("is_success", False))
            run.sim_time += info.get("sim_time", 0.0) - sim0
            run.info = info
            if steps is None:
                break
            t3 = clock()
            obs, info = call("reset", "reset: gymnasium wrappers", env.reset)
            run.t_reset += clock() - t3
            run.resets += 1
            sim0 = info.get("sim_time", 0.0)
    run.t_loop = clock() - t_start
    if prof is not None:
        prof.context = "step"
    return run


def panda_run(env: gym.Env, steps: int, seed: int, prof: Profiler | None) -> Run:
    """Random actions on panda-gym; with ``prof``, its ``PyBullet.step`` (the physics) is timed."""
    saved = None
    if prof is not None and PandaSim is not None:
        saved = PandaSim.step
        PandaSim.step = lambda self: prof.timed(f"{PHYSICS}: 20 stepSimulation (panda)", saved, self)
    try:
        return drive(env, "random", steps, seed, prof)
    finally:
        if saved is not None:
            PandaSim.step = saved


# -- reporting ------------------------------------------------------------------------------
def table(prof: Profiler, context: str, per: int, per_label: str, total_label: str, wrapped_cost: float) -> None:
    """Rows of one context, largest first, per env step (or per reset)."""
    rows = [(g, t, prof.calls[(c, g)]) for (c, g), t in prof.time.items() if c == context and g != LABELS]
    total = sum(t for _, t, _ in rows)
    if not rows or per == 0:
        return
    n_calls = sum(n for _, _, n in rows)
    header = f"  {'where the time goes':<56} {per_label:>10} {'share':>6} {'calls/' + per_label[3:]:>11}"
    print(header)
    print("  " + "-" * (len(header) - 2))
    for group, t, n in sorted(rows, key=lambda r: -r[1]):
        extra = ""
        if group.startswith(PHYSICS) and n and group in prof.physics_blocks:
            extra = f"  ({1e6 * t / n:.0f} us per physics step, {prof.physics_blocks[group] / n:.1f} dynamic blocks)"
        print(f"  {group:<56} {1e6 * t / per:>10.1f} {t / total:>6.1%} {n / per:>11.1f}{extra}")
    print(f"  {total_label:<56} {1e6 * total / per:>10.1f} {1.0:>6.0%}")
    labels = prof.time.get((context, LABELS), 0.0)
    print(f"  (in it, the wrappers' own cost, estimated: {1e6 * n_calls * wrapped_cost / per:.1f} {per_label}, "
          f"{n_calls * wrapped_cost / total:.0%}; outside it, the profiler's labelling {1e6 * labels / per:.1f} "
          f"{per_label})")


def summarise_physics(prof: Profiler, context: str, per: int) -> str:
    t = sum(v for (c, g), v in prof.time.items() if c == context and g.startswith(PHYSICS))
    rest = sum(v for (c, g), v in prof.time.items() if c == context and not g.startswith(PHYSICS) and g != LABELS)
    return f"physics {1e6 * t / per:.0f} us + everything else {1e6 * rest / per:.0f} us per env step"


def cprofile_report(make_env: Callable[[], gym.Env], policy: str, steps: int, seed: int, top: int) -> None:
    """cProfile of a workload, aggregated by module (built-ins by name) and the top functions."""
    env = make_env()
    drive(env, policy, min(100, steps), seed + 99, None)  # warm-up
    pr = cProfile.Profile()
    pr.enable()
    drive(env, policy, steps, seed, None)
    pr.disable()
    env.close()
    stats = pstats.Stats(pr).stats
    by_module: dict[str, float] = collections.defaultdict(float)
    total = 0.0
    for (filename, _, name), (_, _, tottime, _, _) in stats.items():
        if filename == "~":
            key = name  # e.g. "<built-in method pybullet.stepSimulation>"
        else:
            parts = Path(filename).parts
            anchor = next((i for i, part in enumerate(parts) if part in ("jenga_gym", "agents", "site-packages")),
                          None)
            key = "/".join(parts[anchor + (parts[anchor] == "site-packages"):]) if anchor is not None else filename
            if "site-packages" in parts:
                key = key.split("/")[0] + "/*"
        by_module[key] += tottime
        total += tottime
    print(f"\ncProfile, {policy}, {steps} steps (profiler overhead inflates Python code): own time by module")
    for key, t in sorted(by_module.items(), key=lambda kv: -kv[1])[:top]:
        print(f"  {key:<64} {t:7.3f} s {t / total:6.1%}")
    print(f"top {top} functions by own time:")
    ranked = sorted(stats.items(), key=lambda kv: -kv[1][2])[:top]
    for (filename, line, name), (_, ncalls, tottime, cumtime, _) in ranked:
        where = name if filename == "~" else f"{Path(filename).name}:{line}({name})"
        print(f"  {where:<64} {tottime:7.3f} s {ncalls:>8} calls  cum {cumtime:7.3f} s")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python bench/profile_step.py", description=__doc__.splitlines()[0],
                                 epilog="A default run takes under a minute on 2 loaded cores.")
    ap.add_argument("--steps", type=int, default=1500,
                    help="env steps per single-block / panda workload (default 1500)")
    ap.add_argument("--seed", type=int, default=0, help="reset / action-space seed (default 0)")
    ap.add_argument("--workloads", default="random,expert,build",
                    help="comma-separated subset of random, expert, build (default all three)")
    ap.add_argument("--full-build", action="store_true",
                    help="build: the whole 54-block tower from an empty table (1-2 min wall) instead of blocks 40-54")
    ap.add_argument("--build-seed", type=int, default=1,
                    help="reset seed of the build episode (default 1: with the expert of 2026-12, seed 0 collapses "
                         "the pre-built 13-layer tower at block 53, so its stand test would be missing)")
    ap.add_argument("--resets", type=int, default=15,
                    help="resets timed alone, start_layers random (default 15; the aim is a median <= 5 ms)")
    ap.add_argument("--skip-panda", action="store_true", help="leave out the panda-gym baseline")
    ap.add_argument("--cprofile", type=int, default=0, metavar="K",
                    help="also cProfile the expert workload and print its top K modules and functions (default off)")
    args = ap.parse_args(argv)
    workloads = [w.strip() for w in args.workloads.split(",") if w.strip()]
    unknown = sorted(set(workloads) - {"random", "expert", "build"})
    if unknown or not workloads:
        ap.error(f"--workloads takes a comma-separated subset of random, expert, build; got {args.workloads!r}")
    if args.steps < 100:
        ap.error(f"--steps must be >= 100, got {args.steps}")
    if args.cprofile < 0 or args.resets < 0:
        ap.error(f"--cprofile and --resets must be >= 0, got {args.cprofile} and {args.resets}")
    t_start = clock()
    print(machine_info())
    cost = wrapper_cost()
    print(f"one wrapped call costs {1e6 * cost:.2f} us (subtracted nowhere; shown per table)")

    use_panda = PandaSim is not None and not args.skip_panda
    if PandaSim is None and not args.skip_panda:
        print("panda_gym not importable (pip install -e '.[bench]'): no baseline")

    def make(**kwargs) -> Callable[[], gym.Env]:
        def factory() -> gym.Env:
            with quiet_stdout():
                return gym.make("JengaTower-v0", action_mode="cartesian", **kwargs)
        return factory

    build_kwargs = (dict(blocks_per_episode=54, start_layers=0) if args.full_build
                    else dict(blocks_per_episode=15, start_layers=13))
    specs = {
        "random": (make(start_layers="random"), "random", args.steps),
        "expert": (make(start_layers="random"), "expert", args.steps),
        "build": (make(**build_kwargs), "expert", None),
    }
    panda_env = None
    if use_panda:
        with quiet_stdout():
            panda_env = gym.make("PandaPickAndPlace-v3", control_type="ee")
        drive(panda_env, "random", 100, args.seed + 99, None)  # warm-up
        panda_plain = drive(panda_env, "random", args.steps, args.seed, None)
        panda_prof = Profiler()
        panda_instr = panda_run(panda_env, args.steps, args.seed, panda_prof)
        print(f"\n== panda: PandaPickAndPlace-v3 (ee), random actions, {args.steps} steps ==")
        print(f"  {panda_plain.loop_rate:.0f} steps/s with resets, {panda_plain.step_rate:.0f} env.step alone "
              f"(instrumented {panda_instr.loop_rate:.0f}); {summarise_physics(panda_prof, 'step', panda_instr.steps)}")

    def panda_now() -> float | None:
        """Panda's rate (random actions, resets included) now: taken before and after each workload, whose
        ratios use the mean of the two, so that load drift between them hits both sides alike."""
        return drive(panda_env, "random", args.steps // 2, args.seed, None).loop_rate if panda_env else None

    summary: list[str] = []
    for name in workloads:
        make_env, policy, steps = specs[name]
        seed = args.build_seed if name == "build" else args.seed
        env = make_env()
        if steps is not None:
            drive(env, policy, min(100, steps), seed + 99, None)  # warm-up
        panda_before = panda_now()
        plain = drive(env, policy, steps, seed, None)
        panda_after = panda_now()
        panda_rate = (panda_before + panda_after) / 2 if panda_env else None
        prof = Profiler()
        prof.scene = env.unwrapped.scene
        prof.install()
        try:
            instr = drive(env, policy, steps, seed, prof)
        finally:
            prof.uninstall()
        reset_times = []
        if name == "expert" and args.resets:
            for i in range(args.resets):
                t0 = clock()
                env.reset(seed=seed + 1000 + i)
                reset_times.append(clock() - t0)
        env.close()
        what = {"random": "single block, random actions", "expert": "single block, scripted expert",
                "build": f"expert build, {build_kwargs}"}[name]
        print(f"\n== {name}: {what}, {plain.steps} steps, {plain.episodes} episodes ended, "
              f"{plain.successes} successes ==")
        line = f"  uninstrumented: {plain.loop_rate:.0f} steps/s with resets, {plain.step_rate:.0f} env.step alone"
        if panda_rate:
            line += (f" = {plain.loop_rate / panda_rate:.2f}x / {plain.step_rate / panda_rate:.2f}x panda's "
                     f"{panda_rate:.0f} (with resets; {panda_before:.0f} before, {panda_after:.0f} after)")
        print(line)
        if name == "build":
            info = plain.info
            print(f"  seed {seed}: {info.get('blocks_placed')}/{info.get('blocks_to_place')} placed, collapsed "
                  f"{info.get('collapsed')}, tower stood {info.get('tower_stood')}")
        if plain.sim_time:
            print(f"  {plain.sim_time:.1f} sim s in {plain.t_step:.1f} s of env.step: "
                  f"{plain.sim_time / plain.t_step:.1f} sim s per wall s")
        ratio = f" = {plain.step_rate / panda_rate:.2f}x panda" if panda_rate else ""
        if name == "random":
            ratio = f" = {plain.loop_rate / panda_rate:.2f}x panda" if panda_rate else ""
            summary.append(f"random actions, with resets: {plain.loop_rate:.0f} steps/s{ratio} (aim >= 1.2x)")
        elif name == "expert":
            summary.append(f"expert single block, env.step alone: {plain.step_rate:.0f} steps/s{ratio} (aim >= 1.0x)")
        else:
            summary.append(f"expert build {build_kwargs}, env.step alone: {plain.step_rate:.0f} steps/s{ratio}, "
                           f"{plain.sim_time / plain.t_step:.1f} sim s per wall s (aims >= 1.0x and >= 30)")
        if reset_times:
            ms = sorted(1e3 * t for t in reset_times)
            summary.append(f"reset alone, start_layers random, {len(ms)} resets: median {ms[len(ms) // 2]:.1f} ms "
                           f"({ms[0]:.1f}..{ms[-1]:.1f}) (aim <= 5 ms)")
        chooser = "expert.predict" if policy == "expert" else "action_space.sample"
        print(f"  policy ({chooser}): {1e6 * plain.t_policy / plain.steps:.0f} us per step, outside env.step")
        same = instr.digest.hexdigest() == plain.digest.hexdigest() and instr.episodes == plain.episodes
        print(f"  instrumented: {instr.loop_rate:.0f} steps/s with resets, {instr.step_rate:.0f} env.step alone; "
              f"same episodes as uninstrumented: {'yes' if same else 'NO'}")
        if prof.missing:
            print(f"  not found (renamed?), not profiled: {', '.join(prof.missing)}")
        print(f"  per env step: {summarise_physics(prof, 'step', instr.steps)}")
        table(prof, "step", instr.steps, "us/step", "env.step total (instrumented)", cost)
        if instr.resets:
            print(f"  reset: {1e3 * plain.t_reset / plain.resets:.1f} ms per reset uninstrumented "
                  f"({plain.t_reset / (plain.t_loop - plain.t_policy):.0%} of the loop), {instr.resets} resets")
            table(prof, "reset", instr.resets, "us/reset", "env.reset total (instrumented)", cost)

    if panda_env is not None:
        panda_env.close()
    if summary:
        print("\nagainst the aims (x panda: against panda's random actions with resets, measured just before and after "
              "the workload)" if panda_env else "\nagainst the aims (no panda baseline)")
        for line in summary:
            print(f"  {line}")
    if args.cprofile:
        cprofile_report(specs["expert"][0], "expert", args.steps, args.seed, args.cprofile)
    print(f"\ntotal time {clock() - t_start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
