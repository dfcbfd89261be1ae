"""Training of Stable-Baselines3 agents on ``JengaTower-v0`` (the logic behind ``train.py``).

Conventions of rl-baselines3-zoo: hyperparameters in ``hyperparams/<algo>.yml`` (one entry per
environment id), runs in ``logs/<algo>/<env>_<n>/`` holding the model (``<env>.zip``),
``best_model.zip``, ``evaluations.npz``, ``config.yml``, checkpoints and TensorBoard logs.
Every file is written atomically; Ctrl-C saves the model and replay buffer and exits cleanly;
``--resume RUN_DIR`` continues a run, step count and replay buffer included.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.cli import EnvKwargsAction, atomic_write
from agents.policies import ALGOS

__all__ = ["main", "build_parser", "load_hyperparams", "next_run_folder", "train"]

REPO = Path(__file__).resolve().parent.parent
HYPERPARAMS_DIR = REPO / "hyperparams"
OFF_POLICY = ("sac", "td3", "ddpg", "tqc")
# Keys of a hyperparameter entry that are not arguments of the algorithm.
_OWN_KEYS = ("n_timesteps", "n_envs", "env_kwargs", "demos", "pretrain_epochs", "torch_threads", "eval_episodes",
             "hold_actor_steps", "bc_steps")


def load_hyperparams(algo: str, env_id: str, path: str | Path | None = None) -> dict[str, Any]:
    """The YAML entry for ``env_id`` in ``hyperparams/<algo>.yml`` (or ``path``)."""
    path = Path(path) if path else HYPERPARAMS_DIR / f"{algo}.yml"
    if not path.exists():
        raise FileNotFoundError(f"hyperparameter file {str(path)!r} does not exist")
    with open(path) as f:
        entries = yaml.safe_load(f) or {}
    if env_id not in entries:
        raise ValueError(f"{str(path)!r} has no entry for {env_id!r}; it has {sorted(entries)}")
    return dict(entries[env_id])


def next_run_folder(log_folder: str | Path, algo: str, env_id: str) -> Path:
    """``<log_folder>/<algo>/<env_id>_<n>`` with n one more than the last run's."""
    base = Path(log_folder) / algo
    base.mkdir(parents=True, exist_ok=True)
    taken = [int(p.name.rsplit("_", 1)[1]) for p in base.glob(f"{env_id}_*") if p.name.rsplit("_", 1)[1].isdigit()]
    folder = base / f"{env_id}_{max(taken, default=0) + 1}"
    folder.mkdir()
    return folder


def save_model(model, path: Path, with_buffer: bool = True) -> None:
    """The model (``path``, a .zip) and, for off-policy algorithms, its replay buffer beside it."""
    atomic_write(path, lambda tmp: model.save(tmp))
    if with_buffer and getattr(model, "replay_buffer", None) is not None:
        buffer = path.with_name(path.stem + "_replay_buffer.pkl")
        atomic_write(buffer, lambda tmp: model.save_replay_buffer(tmp))


def algo_kwargs(hp: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """The YAML entry as keyword arguments of the algorithm, its names turned into SB3 objects."""
    from stable_baselines3 import HerReplayBuffer
    from stable_baselines3.common.noise import NormalActionNoise

    kwargs = {k: v for k, v in hp.items() if k not in _OWN_KEYS}
    if kwargs.get("replay_buffer_class") == "HerReplayBuffer":
        kwargs["replay_buffer_class"] = HerReplayBuffer
    policy_kwargs = dict(kwargs.get("policy_kwargs") or {})
    if isinstance(policy_kwargs.get("features_extractor_class"), str):
        policy_kwargs["features_extractor_class"] = _import_object(policy_kwargs["features_extractor_class"])
        kwargs["policy_kwargs"] = policy_kwargs
    noise = kwargs.pop("noise_std", None)
    if noise is not None:
        kwargs["action_noise"] = NormalActionNoise(np.zeros(n_actions), float(noise) * np.ones(n_actions))
    return kwargs


def _import_object(dotted: str):
    """``"package.module.Name"`` as the object it names (a YAML file names classes as strings)."""
    import importlib

    module, _, name = dotted.rpartition(".")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError, ValueError):
        raise ValueError(f"cannot import {dotted!r}: give it as package.module.Name") from None


def _make_registered(env_id: str, **env_kwargs):
    """``gym.make`` after registering JengaTower-v0: subprocess workers start without it."""
    import gymnasium as gym

    import jenga_gym  # noqa: F401

    return gym.make(env_id, **env_kwargs)


def make_env(env_id: str, env_kwargs: dict, n_envs: int, seed: int):
    """A vector environment of ``n_envs`` monitored copies (subprocesses when > 1)."""
    from functools import partial

    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    return make_vec_env(partial(_make_registered, env_id), n_envs=n_envs, seed=seed, env_kwargs=env_kwargs,
                        vec_env_cls=SubprocVecEnv if n_envs > 1 else DummyVecEnv)


class _Callbacks:
    """Periodic evaluation on fixed seeds (success rate, best model) and atomic checkpoints."""

    @staticmethod
    def build(run: Path, env_id: str, env_kwargs: dict, eval_freq: int, eval_episodes: int, save_freq: int,
              n_envs: int, seed: int):
        from stable_baselines3.common.callbacks import BaseCallback

        import gymnasium as gym

        from agents.evaluate import episode_options, run_episode

        class SuccessEval(BaseCallback):
            def __init__(self):
                super().__init__()
                self.env = gym.make(env_id, **env_kwargs)
                self.timesteps: list[int] = []
                self.success: list[list[float]] = []
                self.best = -1.0
                path = run / "evaluations.npz"
                if path.exists():  # resuming: keep the curve
                    data = np.load(path)
                    self.timesteps = data["timesteps"].tolist()
                    self.success = data["successes"].tolist()
                    self.best = float(np.max(np.mean(data["successes"], axis=1))) if len(self.timesteps) else -1.0
                self._last = self.timesteps[-1] if self.timesteps else 0

            def _on_training_start(self) -> None:
                if eval_freq > 0 and not self.timesteps:  # the starting point of the curve
                    self.num_timesteps = self.model.num_timesteps
                    self.evaluate()

            def _on_step(self) -> bool:
                if eval_freq > 0 and self.num_timesteps - self._last >= eval_freq:
                    self._last = self.num_timesteps
                    self.evaluate()
                return True

            def evaluate(self) -> float:
                results = [run_episode(self.model, self.env, 10_000 + seed + i,
                                       episode_options(self.env, env_kwargs, i)) for i in range(eval_episodes)]
                rate = [float(r.success) for r in results]
                self.timesteps.append(int(self.num_timesteps))
                self.success.append(rate)
                mean = float(np.mean(rate))
                self.logger.record("eval/success_rate", mean)
                print(f"[eval] {self.num_timesteps} steps: success {mean:.0%} over {eval_episodes} episodes", flush=True)
                atomic_write(run / "evaluations.npz", lambda tmp: np.savez(
                    open(tmp, "wb"), timesteps=np.array(self.timesteps), successes=np.array(self.success)))
                if mean >= self.best:  # ties go to the later, longer-trained model
                    self.best = mean
                    save_model(self.model, run / "best_model.zip", with_buffer=False)
                return mean

        class Checkpoint(BaseCallback):
            def __init__(self):
                super().__init__()
                self._last = 0

            def _on_training_start(self) -> None:
                self._last = self.num_timesteps

            def _on_step(self) -> bool:
                if save_freq > 0 and self.num_timesteps - self._last >= save_freq:
                    self._last = self.num_timesteps
                    save_model(self.model, run / f"{env_id}.zip")
                    _write_state(run, self.model.num_timesteps)
                return True

        return SuccessEval(), Checkpoint()


def _write_state(run: Path, timesteps: int) -> None:
    atomic_write(run / "progress.yml", lambda tmp: tmp.write_text(yaml.safe_dump({"num_timesteps": int(timesteps)})))


def train(args: argparse.Namespace) -> Path:
    """Train as the parsed command line says. :return: the run folder"""
    import torch
    from stable_baselines3.common.utils import set_random_seed

    from agents.policies import _algos

    if args.resume:
        run = Path(args.resume)
        if run.suffix == ".zip":
            run = run.parent
        config_path = run / "config.yml"
        if not config_path.exists():
            raise FileNotFoundError(f"--resume {str(args.resume)!r}: no config.yml in {str(run)!r}")
        config = yaml.safe_load(config_path.read_text())
        args.algo, args.env = config["algo"], config["env"]  # the run's, whatever the flags say
        hp, env_kwargs = config["hyperparams"], config["env_kwargs"]
        n_timesteps = args.n_timesteps or config["n_timesteps"]
        n_envs, seed = config["n_envs"], config["seed"]
        eval_episodes, pretrain_epochs = config["eval_episodes"], 0
    else:
        hp = load_hyperparams(args.algo, args.env, args.hyperparams)
        env_kwargs = {**hp.get("env_kwargs", {}), **args.env_kwargs}
        # Flags given on the command line win over the YAML, the YAML over the built-in defaults.
        pretrain_epochs = _first(args.pretrain_epochs, hp.get("pretrain_epochs"), 0)
        eval_episodes = _first(args.eval_episodes, hp.get("eval_episodes"), 20)
        n_timesteps = int(args.n_timesteps or hp.get("n_timesteps", 100_000))
        n_envs = int(args.n_envs or hp.get("n_envs", 1))
        seed = args.seed
        run = next_run_folder(args.log_folder, args.algo, args.env)
        config = {"algo": args.algo, "env": args.env, "env_kwargs": env_kwargs, "hyperparams": hp,
                  "n_timesteps": n_timesteps, "n_envs": n_envs, "seed": seed, "demos": args.demos or hp.get("demos"),
                  "pretrain_epochs": pretrain_epochs, "eval_episodes": eval_episodes,
                  "command": " ".join(sys.argv)}
        atomic_write(run / "config.yml", lambda tmp: tmp.write_text(yaml.safe_dump(config, sort_keys=False)))
    # One torch thread: two threads collapse to a quarter of the rate when anything else runs.
    algo_cls = _algos()[args.algo]
    torch.set_num_threads(int(hp.get("torch_threads", 1)))
    set_random_seed(seed)
    env = make_env(args.env, env_kwargs, n_envs, seed)
    model_path = run / f"{args.env}.zip"
    if args.resume:
        if not model_path.exists():
            raise FileNotFoundError(f"--resume: no model {str(model_path)!r} to continue")
        model = algo_cls.load(str(model_path), env=env, device="cpu", tensorboard_log=str(run / "tb"))
        buffer = model_path.with_name(model_path.stem + "_replay_buffer.pkl")
        if buffer.exists() and args.algo in OFF_POLICY:
            model.load_replay_buffer(str(buffer))
        print(f"resuming {run} at {model.num_timesteps} steps", flush=True)
    else:
        algo_hp = algo_kwargs(hp, env.action_space.shape[0])
        policy = algo_hp.pop("policy", "MultiInputPolicy")
        model = algo_cls(policy, env, seed=seed, device="cpu", verbose=0, tensorboard_log=str(run / "tb"), **algo_hp)
    demos_spec = config.get("demos")
    anchored = bool(hp.get("hold_actor_steps") or hp.get("bc_steps"))
    if anchored and not demos_spec:
        raise ValueError("hold_actor_steps and bc_steps need demonstrations: give --demos or a demos entry in the YAML")
    callbacks = []
    if demos_spec and (anchored or not args.resume):  # a resumed run needs them only for the anchor
        demos_start = time.perf_counter()
        from agents.demos import to_transitions

        demos = _demos(demos_spec, env_kwargs)
        data = to_transitions(demos)  # once, for the cloning and the anchor
        if not args.resume:
            _use_demos(model, demos, data, int(pretrain_epochs), args.algo)
        anchor = _demo_anchor(model, data, hp, seed, args.algo)
        if anchor is not None:
            callbacks.append(anchor)
        if not args.resume:
            atomic_write(run / "demos_timing.yml", lambda tmp: tmp.write_text(yaml.safe_dump(
                {"wall_seconds": round(time.perf_counter() - demos_start, 1),
                 "what": "recording (if the dataset was missing), replay-buffer seeding and cloning"})))
    evaluator, checkpoint = _Callbacks.build(run, args.env, env_kwargs, args.eval_freq,
                                             int(eval_episodes), args.save_freq,
                                             n_envs, seed)
    callbacks += [evaluator, checkpoint]
    remaining = n_timesteps - model.num_timesteps
    start = time.perf_counter()
    interrupted = False
    previous = signal.getsignal(signal.SIGTERM)
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # a kill saves like Ctrl-C
    try:
        if remaining > 0:
            model.learn(remaining, callback=callbacks, reset_num_timesteps=not args.resume,
                        progress_bar=not args.no_progress, tb_log_name="tb")
    except KeyboardInterrupt:
        interrupted = True
        print(f"\ninterrupted at {model.num_timesteps} steps: saving", flush=True)
    finally:
        signal.signal(signal.SIGTERM, previous)
    save_model(model, model_path)
    _write_state(run, model.num_timesteps)
    wall = time.perf_counter() - start
    atomic_write(run / "timing.yml", lambda tmp: tmp.write_text(yaml.safe_dump(
        {"num_timesteps": int(model.num_timesteps), "wall_seconds_this_session": round(wall, 1),
         "steps_per_second": round(max(model.num_timesteps - (n_timesteps - remaining), 0) / max(wall, 1e-9), 1)})))
    print(f"saved {model_path} ({model.num_timesteps} steps, {wall:.0f} s)", flush=True)
    env.close()
    if not interrupted and (not evaluator.timesteps or evaluator.timesteps[-1] != model.num_timesteps):
        evaluator.init_callback(model)
        evaluator.num_timesteps = model.num_timesteps
        evaluator.evaluate()
    evaluator.env.close()
    if (run / "evaluations.npz").exists():
        _learning_curve(run)
    if interrupted:
        return run
    if args.final_eval_episodes > 0:
        _final_comparison(run, model_path, args, env_kwargs)
    return run


def _first(*values):
    """The first value that is not None."""
    return next(v for v in values if v is not None)


def _demos(spec: str | dict, env_kwargs: dict) -> list:
    """The demonstration episodes of ``spec``: a dataset path, or (from the YAML) ``{path: ...,
    episodes: N, noise: S, suction_flip: P, seed: K, env_kwargs: {...}}``, the dataset recorded
    first with those settings (every episode kept, DART noise; ``env_kwargs`` over the
    training's) when the path does not exist yet."""
    from agents.demos import load_demos, record_demos

    path = str(spec["path"]) if isinstance(spec, dict) else str(spec)
    if isinstance(spec, dict) and not Path(path).exists():
        record = {k: spec[k] for k in ("noise", "suction_flip", "seed") if k in spec}
        record_env = {**env_kwargs, **spec.get("env_kwargs", {})}
        print(f"recording {spec['episodes']} expert episodes into {path} ({record}, env {record_env})", flush=True)
        rec = record_demos(int(spec["episodes"]), record_env, only_success=False, path_or_id=path, **record)
        print(f"recorded {rec.transitions} transitions, {rec.success_rate:.0%} of the episodes successful", flush=True)
    demos = load_demos(path)
    print(f"demonstrations: {len(demos)} episodes from {path}", flush=True)
    return demos


def _use_demos(model, demos: list, data: dict, pretrain_epochs: int, algo: str) -> None:
    """Seed the replay buffer with the demonstrations and behaviour-clone the actor on their
    transitions ``data`` (:func:`agents.demos.to_transitions`)."""
    from agents.demos import clone_actions, demo_labels, fill_replay_buffer

    if algo in OFF_POLICY:
        added = fill_replay_buffer(model, demos)
        print(f"replay buffer seeded with {added} demonstration transitions", flush=True)
    if pretrain_epochs > 0:
        losses = clone_actions(model, data["observation"], demo_labels(data), epochs=pretrain_epochs)
        print(f"policy pretrained for {pretrain_epochs} epochs (loss {losses[0]:.4f} -> {losses[-1]:.4f})", flush=True)


def _demo_anchor(model, data: dict, hp: dict, seed: int, algo: str):
    """The :class:`agents.finetune.DemoAnchor` the YAML asks for (``hold_actor_steps``,
    ``bc_steps``) on the demonstrations' transitions ``data``, or None."""
    hold, bc_steps = int(hp.get("hold_actor_steps", 0)), int(hp.get("bc_steps", 0))
    if hold == 0 and bc_steps == 0:
        return None
    if algo not in OFF_POLICY:
        raise ValueError(f"hold_actor_steps and bc_steps need an off-policy algorithm {OFF_POLICY}, not {algo!r}")
    from agents.demos import BehaviourCloning, demo_labels
    from agents.finetune import DemoAnchor

    return DemoAnchor(BehaviourCloning(model, data["observation"], demo_labels(data)), hold, bc_steps,
                      batch_size=int(hp.get("batch_size", 256)), seed=seed)


def _learning_curve(run: Path) -> None:
    from jenga_gym.plots import plot_learning_curve

    data = np.load(run / "evaluations.npz")
    fig = plot_learning_curve({run.parent.name.upper(): (data["timesteps"], data["successes"])})
    atomic_write(run / "learning_curve.png", lambda tmp: fig.savefig(tmp, dpi=100))


def _final_comparison(run: Path, model_path: Path, args: argparse.Namespace, env_kwargs: dict) -> None:
    from agents.evaluate import evaluate, print_table, summarize, write_outputs

    print(f"evaluating the learned policy beside the scripted expert on {args.final_eval_episodes} seeds", flush=True)
    results = evaluate([str(model_path), "scripted"], env_kwargs, args.final_eval_episodes, seed=args.eval_seed,
                       env_id=args.env, progress=not args.no_progress)
    summary = summarize(results)
    print_table(summary, title=f"{args.algo.upper()} vs scripted, {args.final_eval_episodes} episodes")
    write_outputs(summary, results, run / "comparison",
                  {"env": args.env, "env_kwargs": env_kwargs, "episodes": args.final_eval_episodes, "seed": args.eval_seed})


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="train.py", description="Train an SB3 agent on JengaTower-v0.")
    parser.add_argument("--algo", choices=list(ALGOS), default="sac", help="algorithm (default sac)")
    parser.add_argument("--env", default="JengaTower-v0", help="environment id")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments over the YAML's, e.g. action_mode:joint start_layers:5")
    parser.add_argument("-n", "--n-timesteps", type=int, help="training steps (default: the YAML's)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-envs", type=int, help="parallel environments (subprocesses when > 1)")
    parser.add_argument("-conf", "--hyperparams", help="YAML file (default hyperparams/<algo>.yml)")
    parser.add_argument("--demos", help="demonstrations (from python -m agents.demos) to seed the replay buffer and pretrain")
    parser.add_argument("--pretrain-epochs", type=int, help="behaviour-cloning epochs on --demos (default: the YAML's, else 0)")
    parser.add_argument("--eval-freq", type=int, default=10_000, help="evaluate every N steps (0: never)")
    parser.add_argument("--eval-episodes", type=int, help="episodes per periodic evaluation (default: the YAML's, else 20)")
    parser.add_argument("--save-freq", type=int, default=10_000, help="checkpoint every N steps (0: never)")
    parser.add_argument("-f", "--log-folder", default="logs", help="runs go to <folder>/<algo>/<env>_<n>/")
    parser.add_argument("--resume", help="a run folder (or its model .zip) to continue")
    parser.add_argument("--final-eval-episodes", type=int, default=100,
                        help="episodes of the closing comparison with the scripted expert (0: skip)")
    parser.add_argument("--eval-seed", type=int, default=0, help="first seed of the closing comparison")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def main(argv: list[str] | None = None) -> Path:
    parser = build_parser()
    args = parser.parse_args(argv)
    for name in ("n_timesteps", "n_envs"):
        value = getattr(args, name)
        if value is not None and value < 1:
            parser.error(f"--{name.replace('_', '-')} must be >= 1, got {value}")
    for name in ("eval_freq", "save_freq", "eval_episodes", "final_eval_episodes", "pretrain_epochs"):
        if getattr(args, name) is not None and getattr(args, name) < 0:
            parser.error(f"--{name.replace('_', '-')} must be >= 0, got {getattr(args, name)}")
    if args.demos and not Path(args.demos).exists():
        parser.error(f"--demos {args.demos!r} does not exist")
    try:
        return train(args)
    except (ValueError, FileNotFoundError) as exc:
        parser.exit(2, f"error: {exc}\n")
