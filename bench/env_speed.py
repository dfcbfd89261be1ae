"""Benchmark: JengaTower-v0 environment speed, against panda-gym's PandaPickAndPlace-v3.

``python bench/env_speed.py [--steps N] [--repeat R] [--seed S] [--skip-panda] [--tower-steps M] [--json PATH]``

panda-gym is optional (``pip install -e '.[bench]'``, i.e. ``panda-gym==3.0.7``; it adds only scipy
and leaves gymnasium, pybullet and numpy as they are). Without it, or with ``--skip-panda``, the
baseline column is left out.

Measured in one run (absolute rates drift with machine load: compare the ratios):

1. The single-block task ``gym.make("JengaTower-v0", start_layers="random")`` for both action modes
   (cartesian and joint), driven by random actions (``action_space`` seeded with S) and by
   :class:`agents.scripted.ScriptedExpert`: N env steps per measurement, episodes ending and
   resetting as they happen, so the reset cost is included in the rate (its share is shown). Each
   measurement starts from ``reset(seed=S + round)``, outside the clock. The reset alone is timed
   separately (random start layers, and the extremes 0 and 17 layers).
2. ``PandaPickAndPlace-v3`` (``control_type="ee"``, random actions, its own 50-step time limit) as
   the baseline, in the same rounds. Each round runs every configuration once, in an order rotated
   from round to round (A B C .. / B C .. A / ..), so load drift hits every configuration alike;
   rates are medians over R rounds, and "x panda" is the median over rounds of the rate divided by
   panda's rate in the same round.
3. The whole-tower figure: simulated seconds per wall second while the expert places the last three
   blocks on a 17-layer tower, ``gym.make("JengaTower-v0", blocks_per_episode=3, start_layers=17)``,
   for the physics presets "fast" and "full" (interleaved, R rounds, one episode of at most M steps
   each, reset outside the clock; sim time from ``info["sim_time"]``). The third block completes the
   54-block tower, so the 2 s stand test with every block dynamic is part of the episode. Its "x panda"
   is the env step rate over panda's random-action rate measured just before and after the episode.
   (The whole build from an empty table is ``bench/whole_build.py``.)

Besides the loop rate (policy and resets included), each configuration's rate of ``env.step`` timed
alone is shown, also against panda's loop rate.
"""

from __future__ import annotations

import argparse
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
PACKAGES = ("numpy", "pybullet", "gymnasium", "panda-gym")  # versions on the report's first line
ACTION_MODES = ("cartesian", "joint")
PRESETS = ("fast", "full")
# Issue 18's aims: random actions (resets included) and the expert's env.step alone, each against panda's rate.
AIM_RANDOM, AIM_EXPERT_STEP = 1.2, 1.2
PRESET_TRADES = {
    "fast": "only the top dynamic_layers layers of the settled tower are in the solver while a block is "
            "handled (the rest frozen: static, asleep); after every release the whole tower is dynamic "
            "until every block rests, so placement/collapse are judged with every block dynamic; a held "
            "block clear of everything by 2 cm is solved with fewer iterations and without the cup-block contact; "
            "resting blocks are put to sleep once the tower has settled (contact, each release and the stand "
            "test wake them)",
    "full": "every block dynamic all the time: slowest, most faithful (a hard knock on the top also "
            "moves the lower layers at once)",
}


class Config:
    """One environment and its driver; ``measure`` runs ``steps`` env steps and returns timings."""

    def __init__(self, label: str, make, policy: str, seed: int, action_mode: str | None = None):
        self.label = label
        with quiet_stdout():
            self.env = make()
        self.policy = policy
        self.seed = seed
        self.env.action_space.seed(seed)
        self.expert = ScriptedExpert(action_mode) if policy == "expert" else None
        self.rates: list[float] = []
        self.step_rates: list[float] = []  # env.step timed alone
        self.reset_share: list[float] = []
        self.policy_share: list[float] = []
        self.episodes: list[int] = []
        self.successes: list[int] = []

    def act(self, obs):
        if self.expert is not None:
            return self.expert.predict(obs)[0]
        return self.env.action_space.sample()

    def measure(self, steps: int, round_index: int, record: bool = True) -> float:
        """Run ``steps`` env steps from ``reset(seed=seed + round_index)``. :return: steps/s, resets included
        (kept in the configuration's lists unless ``record`` is False)"""
        env, act = self.env, self.act
        obs, _ = env.reset(seed=self.seed + round_index)
        t_reset = t_policy = t_step = 0.0
        episodes = successes = 0
        clock = time.perf_counter
        t0 = clock()
        for _ in range(steps):
            tp = clock()
            action = act(obs)
            ts = clock()
            obs, _, terminated, truncated, info = env.step(action)
            t_step += clock() - ts
            t_policy += ts - tp
            if terminated or truncated:
                episodes += 1
                successes += bool(info.get("is_success", False))
                tr = clock()
                obs, _ = env.reset()
                t_reset += clock() - tr
        wall = clock() - t0
        rate = steps / wall
        if not record:
            return rate
        self.rates.append(rate)
        self.step_rates.append(steps / t_step)
        self.reset_share.append(t_reset / wall)
        self.policy_share.append(t_policy / wall)
        self.episodes.append(episodes)
        self.successes.append(successes)
        return rate

    def time_resets(self, n: int, options: dict | None = None) -> list[float]:
        times = []
        for i in range(n):
            t0 = time.perf_counter()
            self.env.reset(seed=self.seed + 1000 + i, options=options)
            times.append(time.perf_counter() - t0)
        return times


def rotated(items: list, k: int) -> list:
    k %= len(items)
    return items[k:] + items[:k]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1000, help="env steps per measurement (default 1000)")
    ap.add_argument("--repeat", type=int, default=3,
                    help="rounds; rates are medians over them (default 3, as docs/benchmarks.md's anchors)")
    ap.add_argument("--seed", type=int, default=0, help="reset / action-space seed (default 0)")
    ap.add_argument("--skip-panda", action="store_true", help="leave out the panda-gym baseline")
    ap.add_argument("--tower-steps", type=int, default=600,
                    help="step cap of one whole-tower episode (default 600; the expert needs ~380)")
    ap.add_argument("--resets", type=int, default=15, help="resets timed alone per environment (default 15)")
    add_json_argument(ap)
    args = ap.parse_args(argv)
    if min(args.steps, args.repeat, args.tower_steps, args.resets) < 1:
        ap.error("--steps, --repeat, --tower-steps and --resets must be >= 1")
    t_start = time.perf_counter()
    print(machine_info(PACKAGES))
    use_panda = panda_gym is not None and not args.skip_panda
    if panda_gym is None and not args.skip_panda:
        print("panda_gym not importable (pip install -e '.[bench]'): no baseline")

    # -- 1 and 2: single-block task and the baseline ------------------------------------------
    configs: list[Config] = []
    for mode in ACTION_MODES:
        for policy in ("random", "expert"):
            configs.append(Config(
                f"Jenga {mode} {policy}",
                lambda mode=mode: gym.make(ENV_ID, start_layers="random", action_mode=mode),
                policy, args.seed, mode,
            ))
    panda = None
    if use_panda:
        panda = Config("PandaPickAndPlace-v3 ee random",
                       lambda: gym.make("PandaPickAndPlace-v3", control_type="ee"), "random", args.seed)
        configs.append(panda)

    warm = min(100, args.steps)
    for c in configs:  # warm-up: caches, first-call costs
        c.measure(warm, 10_000)
        for lst in (c.rates, c.step_rates, c.reset_share, c.policy_share, c.episodes, c.successes):
            lst.clear()
    print(f"single-block task: {args.steps} steps per measurement, {args.repeat} rounds, seed {args.seed}, "
          f"order rotated each round")
    for r in range(args.repeat):
        for c in rotated(configs, r):
            c.measure(args.steps, r)

    # Reset alone.
    reset_rows = []
    for mode, c in zip(ACTION_MODES, configs[: 2 * len(ACTION_MODES) : 2], strict=True):  # the random-action ones
        rand = c.time_resets(args.resets)
        lo = c.time_resets(max(3, args.resets // 3), {"start_layers": 0})
        hi = c.time_resets(max(3, args.resets // 3), {"start_layers": 17})
        reset_rows.append((f"Jenga {mode}", rand, lo, hi))
    if panda is not None:
        reset_rows.append(("PandaPickAndPlace-v3", panda.time_resets(args.resets), None, None))

    # -- 3: whole tower ---------------------------------------------------------------------
    tower = {}
    for preset in PRESETS:
        with quiet_stdout():
            tower[preset] = {"env": gym.make(ENV_ID, blocks_per_episode=3, start_layers=17, physics=preset),
                             "ratio": [], "rate": [], "wall": [], "sim": [], "steps": [], "placed": [], "ok": []}
    expert = ScriptedExpert("cartesian")
    for r in range(args.repeat):
        for preset in rotated(list(PRESETS), r):
            d = tower[preset]
            env = d["env"]
            panda_before = panda.measure(min(500, args.steps), 20_000 + r, record=False) if panda is not None else None
            obs, info = env.reset(seed=args.seed + r)
            sim0 = info["sim_time"]
            n = 0
            t0 = time.perf_counter()
            while n < args.tower_steps:
                obs, _, terminated, truncated, info = env.step(expert.predict(obs)[0])
                n += 1
                if terminated or truncated:
                    break
            wall = time.perf_counter() - t0
            sim = info["sim_time"] - sim0
            d["ratio"].append(sim / wall)
            d["rate"].append(n / wall)
            d["wall"].append(wall)
            d["sim"].append(sim)
            d["steps"].append(n)
            d["placed"].append(info["blocks_placed"])
            d["ok"].append(bool(info["is_success"]) and not info["collapsed"])
            if panda is not None:
                panda_rate = 0.5 * (panda_before + panda.measure(min(500, args.steps), 30_000 + r, record=False))
                d.setdefault("x_panda", []).append(n / wall / panda_rate)

    # -- report -----------------------------------------------------------------------------
    med = statistics.median
    print()
    print("1/2. env steps/s (random actions / scripted expert; resets included as they happen)")
    header = (f"{'configuration':<34} {'steps/s':>8} {'(best)':>8} {'x panda':>8} {'step alone':>10} "
              f"{'x panda':>8} {'eps/run':>7} {'success':>7} {'reset %':>7} {'policy %':>8}")
    print(header)
    print("-" * len(header))
    for c in configs:
        if panda is not None and c is not panda:
            ratio = f"{med([a / b for a, b in zip(c.rates, panda.rates, strict=True)]):>7.2f}x"
        elif c is panda:
            ratio = f"{'1.00x':>8}"
        else:
            ratio = f"{'-':>8}"
        alone = f"{med(c.step_rates):>10.0f}"
        if panda is not None:
            alone += f" {med([a / b for a, b in zip(c.step_rates, panda.rates, strict=True)]):>7.2f}x"
        else:
            alone += f" {'-':>8}"
        eps = med(c.episodes)
        succ = (f"{sum(c.successes) / sum(c.episodes):>7.0%}" if c.policy == "expert" and sum(c.episodes)
                else f"{'-':>7}")
        print(f"{c.label:<34} {med(c.rates):>8.0f} {max(c.rates):>8.0f} {ratio} {alone} {eps:>7.0f} {succ} "
              f"{100 * med(c.reset_share):>6.1f}% {100 * med(c.policy_share):>7.1f}%")
    print("steps/s: median over rounds (best beside it); x panda: median over rounds of rate / panda's rate in "
          "the same round; step alone: steps per second of time inside env.step (no policy, no reset), and its "
          "x panda against panda's steps/s (random actions, resets included: the 2026-12-15 figure of "
          "docs/benchmarks.md); "
          "eps/run: episodes ended per measurement; reset %, policy %: share of the wall time "
          "in env.reset() and in choosing the action (action_space.sample() or expert.predict()).")
    print()
    print("reset alone (ms per reset: median, min..max)")
    for label, rand, lo, hi in reset_rows:
        what = "random start layers" if lo is not None else "reset              "
        line = f"  {label:<22} {what} {1e3 * med(rand):6.1f} ({1e3 * min(rand):.1f}..{1e3 * max(rand):.1f})"
        if lo is not None:
            line += f" | 0 layers {1e3 * med(lo):6.1f} | 17 layers (51 blocks) {1e3 * med(hi):6.1f}"
        print(line)

    def x_panda(rates: list[float]) -> float | None:
        return None if panda is None else med([a / b for a, b in zip(rates, panda.rates, strict=True)])

    figures = {"configurations": {}, "panda_rate": med(panda.rates) if panda is not None else None}
    for c in configs:
        if c is not panda:
            figures["configurations"][c.label] = {"rate": med(c.rates), "x_panda": x_panda(c.rates),
                                                  "step_alone": med(c.step_rates),
                                                  "step_alone_x_panda": x_panda(c.step_rates)}
    figures["reset_ms"] = {label: 1e3 * med(rand) for label, rand, _, _ in reset_rows}
    aims = []
    for policy, key, target, what in (("random", "x_panda", AIM_RANDOM, "env step, random actions, resets included"),
                                      ("expert", "step_alone_x_panda", AIM_EXPERT_STEP,
                                       "env.step alone, driven by the scripted expert")):
        ratios = [figures["configurations"][f"Jenga {mode} {policy}"][key] for mode in ACTION_MODES]
        known = None not in ratios
        measured = " / ".join(f"{r:.2f}x" for r in ratios) + " panda" if known else "-"
        met = min(ratios) >= target if known else None
        aims.append(aim(f"{what} ({' / '.join(ACTION_MODES)})", measured, f">= {target:.1f}x", met))
        if known:
            print(f"aim: {what}, every action mode >= {target:.1f}x panda-gym: {measured} "
                  f"{'met' if met else 'NOT met'}")

    print()
    print(f"3. whole tower: expert places blocks 52-54 on a 17-layer tower (blocks_per_episode=3, start_layers=17, "
          f"cartesian), one episode (<= {args.tower_steps} steps) per round, {args.repeat} rounds")
    header = (f"{'preset':<7} {'sim s / wall s':>14} {'(best)':>8} {'env steps/s':>11} {'x panda':>8} {'steps':>6} "
              f"{'sim s':>6} {'wall s':>7} {'placed':>6} {'ok':>5}")
    print(header)
    print("-" * len(header))
    for preset in PRESETS:
        d = tower[preset]
        x_panda = f"{med(d['x_panda']):>7.2f}x" if d.get("x_panda") else f"{'-':>8}"
        print(f"{preset:<7} {med(d['ratio']):>14.2f} {max(d['ratio']):>8.2f} {med(d['rate']):>11.0f} {x_panda} "
              f"{med(d['steps']):>6.0f} {med(d['sim']):>6.2f} {med(d['wall']):>7.2f} {min(d['placed']):>4}/3 "
              f"{sum(d['ok']):>2}/{len(d['ok'])}")
    for preset in PRESETS:
        cfg = PhysicsConfig.preset(preset)
        print(f"  {preset}: dt 1/{1 / cfg.time_step:.0f} s, {cfg.solver_iterations} solver iterations, "
              f"{cfg.substeps} substeps per env step, dynamic_layers {cfg.dynamic_layers}, free_air_iterations "
              f"{cfg.free_air_iterations}, free_air_cup_collision {cfg.free_air_cup_collision}, "
              f"sleep_resting_blocks {cfg.sleep_resting_blocks}, sleeping {cfg.sleeping}: "
              f"{PRESET_TRADES[preset]}")
    print("  ok: all 3 placed, no collapse and the finished tower stood 2 s (is_success); "
          "sim s includes that stand test")

    figures["tower_top_three"] = {preset: {"sim_per_wall": med(d["ratio"]), "rate": med(d["rate"])}
                                  for preset, d in tower.items()}
    write_results(args.json, "env_speed", vars(args), figures, aims)
    for c in configs:
        c.env.close()
    for d in tower.values():
        d["env"].close()
    print()
    print(f"load avg at the end {load_avg()} | total time {time.perf_counter() - t_start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
