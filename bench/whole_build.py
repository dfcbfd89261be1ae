"""Benchmark: the whole 54-block build by the scripted expert, against panda-gym's PandaPickAndPlace-v3.

``python bench/whole_build.py [--builds N] [--seed S] [--presets fast[,fast-top,full,...]] [--panda-steps M]
[--fresh-world] [--skip-panda] [--json PATH]``

``fast-top`` is ``fast`` with ``PhysicsConfig.release_wakes_tower=False`` (a release wakes only the dynamic
top layers; opt-in while its outcomes are checked).

Each round builds the tower once from an empty table per physics preset
(``gym.make("JengaTower-v0", blocks_per_episode=54, start_layers=0, physics=preset)``, cartesian,
:class:`agents.scripted.ScriptedExpert`, reset seed S + round, the reset outside the clock), in an
order rotated from round to round. Only the time inside ``env.step`` is counted (the expert's own
time is not), and the build's last step includes the 2 s stand test with every block dynamic.
Right before and right after each build, panda-gym's ``PandaPickAndPlace-v3`` (``control_type="ee"``,
random actions, resets included as they happen) runs M steps; the build's "x panda" is its
env.step rate over the mean of those two panda rates, so load drift hits both alike. Figures are
medians over the N rounds; absolute rates drift with machine load, compare the ratios.

``--fresh-world`` sets ``PhysicsConfig.keep_world=False`` in every preset (a fresh world per reset,
with Bullet's tree broadphase: slower resets, which a build hardly has, and slightly cheaper steps on
a tall tower). Printed per preset: env.step steps/s, x panda, simulated seconds per wall second of env.step
(``info["sim_time"]``), blocks placed, and whether the tower was built and stood.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time

from common import add_json_argument, aim, load_avg, machine_info, quiet_stdout, write_results  # checkout on sys.path

with quiet_stdout():
    import gymnasium as gym
    import pybullet  # noqa: F401  (its banner goes to fd 1 on import)

    import jenga_gym  # registers JengaTower-v0
    from agents.scripted import ScriptedExpert
    from jenga_gym.sim import PhysicsConfig

    try:
        import panda_gym  # noqa: F401  (registers the Panda envs)
    except ImportError:
        panda_gym = None

ENV_ID = jenga_gym.ENV_ID
PACKAGES = ("numpy", "pybullet", "gymnasium", "panda-gym")
AIM_RATIO, AIM_SIM_RATE = 1.0, 30.0  # the aims for the whole build


def panda_rate(env, steps: int) -> float:
    """Random-action steps/s of panda-gym, resets included as episodes end."""
    env.reset()
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t0)


def build(env, expert: ScriptedExpert, seed: int) -> dict[str, float]:
    """One whole build, env.step timed alone."""
    obs, info = env.reset(seed=seed)
    sim0, steps, in_step = info["sim_time"], 0, 0.0
    clock = time.perf_counter
    while True:
        action = expert.predict(obs)[0]
        t0 = clock()
        obs, _, terminated, truncated, info = env.step(action)
        in_step += clock() - t0
        steps += 1
        if terminated or truncated:
            break
    return {"rate": steps / in_step, "sim_rate": (info["sim_time"] - sim0) / in_step, "steps": steps,
            "wall": in_step, "placed": info["blocks_placed"], "built": bool(info["is_success"])}


def physics_of(name: str) -> PhysicsConfig:
    """A preset of :meth:`PhysicsConfig.preset`, or ``fast-top``."""
    if name == "fast-top":
        return dataclasses.replace(PhysicsConfig.preset("fast"), release_wakes_tower=False)
    return PhysicsConfig.preset(name)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--builds", type=int, default=3, help="rounds: builds per preset (default 3)")
    ap.add_argument("--seed", type=int, default=0, help="reset seed of the first round (default 0)")
    ap.add_argument("--presets", default="fast", help="comma-separated physics presets (default fast)")
    ap.add_argument("--panda-steps", type=int, default=1000, help="panda steps before and after each build")
    ap.add_argument("--fresh-world", action="store_true", help="keep_world=False in every preset")
    ap.add_argument("--skip-panda", action="store_true", help="leave out the panda-gym baseline")
    add_json_argument(ap)
    args = ap.parse_args(argv)
    presets = [name.strip() for name in args.presets.split(",") if name.strip()]
    for name in presets:
        try:
            physics_of(name)
        except ValueError as err:
            ap.error(str(err))
    if args.builds < 1 or args.panda_steps < 1:
        ap.error("--builds and --panda-steps must be >= 1")
    print(machine_info(PACKAGES))
    use_panda = panda_gym is not None and not args.skip_panda
    if panda_gym is None and not args.skip_panda:
        print("panda_gym not importable (pip install -e '.[bench]'): no baseline")
    with quiet_stdout():
        envs = {name: gym.make(ENV_ID, blocks_per_episode=54, start_layers=0,
                               physics=dataclasses.replace(physics_of(name), keep_world=not args.fresh_world))
                for name in presets}
        panda = gym.make("PandaPickAndPlace-v3", control_type="ee") if use_panda else None
    if panda is not None:
        panda.action_space.seed(args.seed)
        panda_rate(panda, min(200, args.panda_steps))  # warm-up
    expert = ScriptedExpert("cartesian")
    results: dict[str, list[dict[str, float]]] = {name: [] for name in presets}
    for r in range(args.builds):
        order = presets[r % len(presets):] + presets[:r % len(presets)]
        for name in order:
            before = panda_rate(panda, args.panda_steps) if panda is not None else None
            row = build(envs[name], expert, args.seed + r)
            if panda is not None:
                row["panda"] = 0.5 * (before + panda_rate(panda, args.panda_steps))
                row["ratio"] = row["rate"] / row["panda"]
            results[name].append(row)
            extra = f", panda {row['panda']:.0f} steps/s, {row['ratio']:.2f}x" if panda is not None else ""
            print(f"round {r + 1}/{args.builds} {name}: {row['steps']} steps, {row['rate']:.0f} steps/s, "
                  f"{row['sim_rate']:.1f} sim s per wall s{extra}, placed {row['placed']}/54, "
                  f"built {row['built']}", flush=True)

    med = statistics.median
    print()
    print(f"whole 54-block build by the expert (cartesian, from an empty table), env.step alone, "
          f"median of {args.builds} rounds")
    header = (f"{'preset':<8} {'steps/s':>8} {'x panda':>8} {'sim s / wall s':>14} {'steps':>6} {'wall s':>7} "
              f"{'placed':>7} {'built':>6}")
    print(header)
    print("-" * len(header))
    for name, rows in results.items():
        ratio = f"{med(r['ratio'] for r in rows):>7.2f}x" if panda is not None else f"{'-':>8}"
        print(f"{name:<8} {med(r['rate'] for r in rows):>8.0f} {ratio} {med(r['sim_rate'] for r in rows):>14.1f} "
              f"{med(r['steps'] for r in rows):>6.0f} {med(r['wall'] for r in rows):>7.1f} "
              f"{min(r['placed'] for r in rows):>4}/54 {sum(r['built'] for r in rows):>3}/{len(rows)}")
    figures = {name: {"rate": med(r["rate"] for r in rows), "sim_per_wall": med(r["sim_rate"] for r in rows),
                      "x_panda": med(r["ratio"] for r in rows) if panda is not None else None,
                      "steps": med(r["steps"] for r in rows), "wall": med(r["wall"] for r in rows),
                      "placed_min": min(r["placed"] for r in rows), "built": sum(r["built"] for r in rows),
                      "builds": len(rows)}
               for name, rows in results.items()}
    aims = []
    if "fast" in figures:
        fast = figures["fast"]
        ratio, sim_rate = fast["x_panda"], fast["sim_per_wall"]
        met = None if ratio is None else ratio >= AIM_RATIO and sim_rate >= AIM_SIM_RATE
        measured = ("-" if ratio is None else f"{ratio:.2f}x") + f", {sim_rate:.1f} simulated s per wall s"
        aims.append(aim("the whole 54-block build by the expert, env.step alone", measured,
                        f">= {AIM_RATIO:.1f}x and >= {AIM_SIM_RATE:.0f}", met))
        line = f"aims (fast): >= {AIM_SIM_RATE:.0f} sim s per wall s: {sim_rate:.1f} " \
               f"{'met' if sim_rate >= AIM_SIM_RATE else 'NOT met'}"
        if ratio is not None:
            line += f"; >= {AIM_RATIO:.1f}x panda: {ratio:.2f}x {'met' if ratio >= AIM_RATIO else 'NOT met'}"
        print(line)
    print("x panda: the build's env.step rate over PandaPickAndPlace-v3's random-action rate (resets included), "
          "measured just before and after the build")
    write_results(args.json, "whole_build", vars(args), figures, aims)
    for env in envs.values():
        env.close()
    if panda is not None:
        panda.close()
    print(f"load avg at the end {load_avg()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
