"""Benchmark: SAC training throughput on JengaTower-v0, against SAC on panda-gym's PandaPickAndPlace-v3.

``python bench/train_speed.py [--steps N] [--repeat R] [--seed S] [--skip-panda] [--json PATH]``

Both models are SAC + HER with the settings of ``hyperparams/sac_online.yml`` (MultiInputPolicy, 3 x 256
units, batch 256, one gradient step per env step, one torch thread), so the comparison is of the
environments' cost inside a training loop: an env step plus a gradient step. Each model first
fills ``learning_starts`` steps (outside the clock); then every round trains each model for N env
steps, in an order alternating from round to round so load drift hits both alike. The rates are
medians over R rounds; "x panda" is the median over rounds of Jenga's rate divided by panda's rate
in the same round. Each model's time is also split, per env step, into its environment's ``step``, its
gradient steps (``model.train``, the replay sampling included) and the rest of SB3's loop. panda-gym is the
optional ``bench`` extra (``pip install -e '.[bench]'``).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from common import add_json_argument, aim, load_avg, machine_info, quiet_stdout, write_results  # checkout on sys.path

with quiet_stdout():
    import gymnasium as gym
    import torch
    from stable_baselines3 import SAC, HerReplayBuffer

    import jenga_gym  # registers JengaTower-v0
    from agents.training import algo_kwargs, load_hyperparams

    try:
        import panda_gym  # noqa: F401  (registers the Panda envs)
    except ImportError:
        panda_gym = None

ENV_ID = jenga_gym.ENV_ID
# Online SAC's settings (the shipped sac.yml is a clone with no online steps to time).
ONLINE_SAC = Path(__file__).resolve().parents[1] / "hyperparams" / "sac_online.yml"
PACKAGES = ("numpy", "pybullet", "gymnasium", "stable-baselines3", "torch", "panda-gym")  # on the first line
_LEARNING_STARTS = 500  # steps of random actions before the clock starts (both models)
AIM_RATIO = 1.0  # issue 18: SAC + HER training at least as fast as on panda


def make_model(env_id: str, seed: int, **env_kwargs) -> SAC:
    """SAC + HER as ``hyperparams/sac_online.yml`` trains JengaTower-v0; panda gets the same settings
    with the default features extractor (``agents.features.JengaFeatures`` reads Jenga's
    observation layout only)."""
    hp = algo_kwargs(load_hyperparams("sac", ENV_ID, ONLINE_SAC), n_actions=1)
    policy_kwargs = dict(hp.get("policy_kwargs") or {})
    if env_id != ENV_ID:
        policy_kwargs.pop("features_extractor_class", None)
    with quiet_stdout():
        env = gym.make(env_id, **env_kwargs)
    return SAC(
        "MultiInputPolicy", env, seed=seed, device="cpu", verbose=0,
        learning_starts=_LEARNING_STARTS, buffer_size=100_000, batch_size=hp["batch_size"], gamma=hp["gamma"],
        tau=hp["tau"], learning_rate=hp["learning_rate"], replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=hp["replay_buffer_kwargs"], policy_kwargs=policy_kwargs,
    )


def time_parts(model: SAC) -> dict[str, float]:
    """Wrap the model's gradient steps (``model.train``) and its environment's ``step`` (the unwrapped
    env's, below gymnasium's wrappers) with timers. :return: their accumulated seconds, by part"""
    seconds = {"env.step": 0.0, "gradient steps": 0.0}

    def timed(part: str, fn):
        def call(*args, **kwargs):
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                seconds[part] += time.perf_counter() - start
        return call

    env = model.get_env().envs[0].unwrapped
    env.step = timed("env.step", env.step)  # instance attributes: what SB3 and the wrappers call
    model.train = timed("gradient steps", model.train)
    return seconds


def train_rate(model: SAC, steps: int, parts: dict[str, float]) -> tuple[float, dict[str, float]]:
    """Train ``steps`` env steps. :return: env steps per second, and ms per env step by part"""
    before = dict(parts)
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False, progress_bar=False)
    wall = time.perf_counter() - start
    split = {part: 1000 * (parts[part] - before[part]) / steps for part in parts}
    split["the rest"] = 1000 * wall / steps - sum(split.values())
    return steps / wall, split


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python bench/train_speed.py", description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000, help="env steps per model per round (default 1000)")
    parser.add_argument("--repeat", type=int, default=3, help="rounds (default 3)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--skip-panda", action="store_true", help="leave the panda baseline out")
    add_json_argument(parser)
    args = parser.parse_args(argv)
    if args.steps < 1 or args.repeat < 1:
        parser.error(f"--steps and --repeat must be >= 1, got {args.steps} and {args.repeat}")
    use_panda = panda_gym is not None and not args.skip_panda
    if panda_gym is None and not args.skip_panda:
        print("panda-gym is not installed (pip install -e '.[bench]'): baseline left out")
    torch.set_num_threads(1)
    print(machine_info(PACKAGES))
    models = {f"{ENV_ID} (cartesian)": make_model(ENV_ID, args.seed, action_mode="cartesian")}
    if use_panda:
        models["PandaPickAndPlace-v3 (ee)"] = make_model("PandaPickAndPlace-v3", args.seed)
    for model in models.values():  # fill learning_starts outside the clock
        model.learn(_LEARNING_STARTS, progress_bar=False)
    timers = {label: time_parts(model) for label, model in models.items()}
    rates: dict[str, list[float]] = {label: [] for label in models}
    splits: dict[str, list[dict[str, float]]] = {label: [] for label in models}
    labels = list(models)
    for r in range(args.repeat):
        for label in labels if r % 2 == 0 else labels[::-1]:
            rate, split = train_rate(models[label], args.steps, timers[label])
            rates[label].append(rate)
            splits[label].append(split)
        print(f"round {r + 1}/{args.repeat}: " + ", ".join(f"{k} {v[-1]:.1f} steps/s" for k, v in rates.items()),
              flush=True)
    print(f"\nSAC + HER training, {args.steps} env steps (and as many gradient steps) per round, "
          f"median of {args.repeat} rounds:")
    med = statistics.median
    panda = rates.get("PandaPickAndPlace-v3 (ee)")
    jenga = f"{ENV_ID} (cartesian)"
    ratio = med(a / b for a, b in zip(rates[jenga], panda, strict=True)) if panda else None
    for label, values in rates.items():
        line = f"  {label:28s} {med(values):7.1f} env steps/s"
        if ratio is not None and label == jenga:
            line += f"   {ratio:.2f} x panda"
        print(line)
    figures = {label: {"rate": med(rates[label]), "ms_per_step": {part: med(split[part] for split in values)
                                                                 for part in values[0]}}
               for label, values in splits.items()}
    print("  ms per env step (median over rounds): " + "; ".join(
        f"{label.split()[0]}: " + ", ".join(f"{part} {ms:.2f}" for part, ms in figure["ms_per_step"].items())
        for label, figure in figures.items()))
    print(f"load avg after: {load_avg()}")
    measured = "-" if ratio is None else \
        f"{ratio:.2f}x ({figures[jenga]['rate']:.1f} vs {med(panda):.1f} env steps/s)"
    write_results(args.json, "train_speed", vars(args), figures,
                  [aim("SAC + HER training (`hyperparams/sac_online.yml`'s settings)", measured, f">= {AIM_RATIO:.1f}x",
                       None if ratio is None else ratio >= AIM_RATIO)])


if __name__ == "__main__":
    main()
