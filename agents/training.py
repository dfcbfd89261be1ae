"""Training of Stable-Baselines3 agents on ``JengaTower-v0`` (the logic behind ``train.py``).

Conventions of rl-baselines3-zoo: hyperparameters in ``hyperparams/<algo>.yml`` (one entry per
environment id), runs in ``logs/<algo>/<env>_<n>/`` (the files are listed in :mod:`agents.runs`).
As in the zoo's ``ExperimentManager``, a session is first its settings, a :class:`TrainConfig`
(command-line flags over the YAML entry over the built-in :data:`DEFAULTS`; a resumed run takes its
own ``config.yml``), then the steps of an :class:`Experiment`: set-up (environment, model,
demonstrations and their anchor, callbacks), learning, saving, and the closing comparison with the
scripted expert. Every file is written atomically; Ctrl-C (or SIGTERM) saves the model and replay
buffer and exits cleanly; ``--resume RUN_DIR`` continues a run, step count and replay buffer included.

**Hyperparameter files**: ``-conf PATH`` is read as given. Without it, ``<algo>.yml`` is the first of

1. ``./hyperparams/<algo>.yml``, in the working directory (the zoo's convention, and a way to
   override the shipped files);
2. ``hyperparams/<algo>.yml`` of the source checkout this module is in (a checkout, or an
   editable install);
3. the copy shipped inside the installed package as ``agents.hyperparams`` (package data).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
from dataclasses import dataclass
from functools import partial
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
import yaml

import jenga_gym  # noqa: F401  (registers JengaTower-v0, in subprocess workers too)
from agents.cli import EnvKwargsAction, signals_interrupt
from agents.distributed import add_ray_argument
from agents.io import atomic_write
from agents.policies import ALGOS, algo_class
from agents.runs import (
    COMPARISON,
    CONFIG,
    DEMOS_TIMING,
    EVALUATIONS,
    LEARNING_CURVE,
    TENSORBOARD,
    TIMING,
    model_file,
    next_run_folder,
    portable_command,
    read_block_outcomes,
    read_evaluations,
    replay_buffer_file,
    save_model,
    write_progress,
    write_yaml,
)
from jenga_gym import ENV_ID
from jenga_gym.extras import exits_on_missing_extra, require
from jenga_gym.validation import is_int_in

if TYPE_CHECKING:
    from importlib.resources.abc import Traversable

__all__ = ["OFF_POLICY", "DEFAULTS", "TrainConfig", "Experiment", "train", "hyperparams_file", "load_hyperparams",
           "algo_kwargs", "policy_kwargs", "make_env", "build_parser", "main"]

OFF_POLICY = ("sac", "td3", "ddpg", "tqc")
CHECKOUT_HYPERPARAMS = Path(__file__).resolve().parent.parent / "hyperparams"
# What a run gets when neither the command line nor the YAML entry says.
DEFAULTS: dict[str, int] = {"n_timesteps": 100_000, "n_envs": 1, "pretrain_epochs": 0, "eval_episodes": 20}
# Keys of a hyperparameter entry that are not arguments of the algorithm.
_OWN_KEYS = ("n_timesteps", "n_envs", "env_kwargs", "demos", "pretrain_epochs", "torch_threads", "eval_episodes",
             "hold_actor_steps", "bc_steps", "chain_eval", "dagger", "expert", "residual", "bc_suction_loss")
RESIDUAL_BASE = "residual_base.zip"  # a residual run's copy of its frozen base, beside the run's models


# -- hyperparameters -----------------------------------------------------------------------------
def hyperparams_file(algo: str, path: str | Path | None = None) -> Path | Traversable:
    """The YAML file to read: ``path`` if given, else ``<algo>.yml`` where the module docstring says.

    :raise FileNotFoundError: ``path`` does not exist, or no ``<algo>.yml`` is found
    """
    if path:
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"hyperparameter file {str(path)!r} does not exist")
        return path
    name = f"{algo}.yml"
    for folder in (Path("hyperparams"), CHECKOUT_HYPERPARAMS):
        if (folder / name).is_file():
            return folder / name
    try:
        shipped = resources.files("agents.hyperparams") / name
    except (ModuleNotFoundError, TypeError):  # not installed, or installed before the YAMLs were shipped
        shipped = None
    if shipped is not None and shipped.is_file():
        return shipped
    raise FileNotFoundError(f"no hyperparameter file {name!r} in ./hyperparams/, {CHECKOUT_HYPERPARAMS}/ or the "
                            f"installed package; give one with -conf")


def load_hyperparams(algo: str, env_id: str, path: str | Path | None = None) -> dict[str, Any]:
    """The YAML entry for ``env_id`` in ``hyperparams/<algo>.yml`` (:func:`hyperparams_file`), or in ``path``."""
    file = hyperparams_file(algo, path)
    with file.open() as f:
        entries = yaml.safe_load(f) or {}
    if env_id not in entries:
        raise ValueError(f"{str(file)!r} has no entry for {env_id!r}; it has {sorted(entries)}")
    return dict(entries[env_id])


def _first(*values):
    """The first value that is not None."""
    return next(v for v in values if v is not None)


# -- the settings of a session -------------------------------------------------------------------
@dataclass(frozen=True)
class TrainConfig:
    """The settings of one training session, checked.

    The fields up to ``command`` say what the run is and are its ``config.yml``
    (:meth:`run_settings`); the others say how this session goes and come from the command line
    every time, a resumed run's included.

    :param algo: one of :data:`agents.policies.ALGOS`
    :param env_id: the Gymnasium id
    :param env_kwargs: the environment's arguments (the YAML's with the command line's over them)
    :param hyperparams: the YAML entry, as read
    :param n_timesteps: total environment steps of the run (a resumed run's included; 0: no online
        training, the run is its demonstrations' clone, evaluated and saved)
    :param n_envs: parallel environments (subprocesses when > 1)
    :param seed: of the model, the environments and the periodic evaluation's episodes
    :param demos: a dataset path, or the YAML's ``{path, episodes, noise, ...}`` to record it when missing,
        or a list of these (their episodes pooled)
    :param pretrain_epochs: behaviour-cloning epochs on ``demos`` before online training
    :param eval_episodes: episodes per periodic evaluation
    :param command: the command line that started the run
    :param log_folder: runs go to ``<log_folder>/<algo>/<env_id>_<n>/``
    :param eval_freq: steps between periodic evaluations (0: only one at the end)
    :param save_freq: steps between checkpoints (0: none)
    :param final_eval_episodes: episodes of the closing comparison with the scripted expert (0: none)
    :param eval_seed: first seed of the closing comparison
    :param progress: show progress bars
    :param ray_address: record missing demonstrations with their attempts as Ray tasks
        (:mod:`agents.distributed`; None: in this process)
    :param resume: the run folder this session continues (None: a new run)
    :param run_id: a new run's number N in ``<log_folder>/<algo>/<env>_N`` (None: the next free one)
    """

    algo: str
    env_id: str
    env_kwargs: dict[str, Any]
    hyperparams: dict[str, Any]
    n_timesteps: int = DEFAULTS["n_timesteps"]
    n_envs: int = DEFAULTS["n_envs"]
    seed: int = 0
    demos: str | dict[str, Any] | list | None = None
    pretrain_epochs: int = DEFAULTS["pretrain_epochs"]
    eval_episodes: int = DEFAULTS["eval_episodes"]
    command: str = ""
    log_folder: Path = Path("logs")
    eval_freq: int = 10_000
    save_freq: int = 10_000
    final_eval_episodes: int = 100
    eval_seed: int = 0
    progress: bool = True
    ray_address: str | None = None
    resume: Path | None = None
    run_id: int | None = None

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ValueError(f"algo must be one of {list(ALGOS)}, got {self.algo!r}")
        for name, least in (("n_timesteps", 0), ("n_envs", 1), ("pretrain_epochs", 0), ("eval_episodes", 0),
                            ("eval_freq", 0), ("save_freq", 0), ("final_eval_episodes", 0)):
            value = getattr(self, name)
            if not is_int_in(value, least):
                raise ValueError(f"{name} must be an int >= {least}, got {value!r}")
        if self.run_id is not None and not is_int_in(self.run_id, 1):
            raise ValueError(f"run_id must be an int >= 1, got {self.run_id!r}")
        self.chain_eval  # noqa: B018  (a bad chain_eval entry is refused before a run folder is made)
        self.expert_settings  # noqa: B018  (so is a bad expert entry)
        self.bc_suction_loss  # noqa: B018  (and a bad suction loss)
        if self.dagger.rounds and not (self.demos and self.pretrain_epochs > 0 and self.algo in OFF_POLICY):
            raise ValueError(f"dagger rounds start from a clone: they need demonstrations, pretrain_epochs > 0 and an "
                             f"off-policy algorithm {OFF_POLICY} (got demos {self.demos!r}, pretrain_epochs "
                             f"{self.pretrain_epochs}, algo {self.algo!r})")
        demo_entries(self.demos)  # so is a bad demos entry
        if self.residual is not None and (self.algo != "ppo" or self.demos or self.pretrain_epochs):
            raise ValueError(f"a residual entry trains PPO on a frozen base, with no demonstrations of its own (got "
                             f"algo {self.algo!r}, demos {self.demos!r}, pretrain_epochs {self.pretrain_epochs})")
        if self.residual is not None and self.resume is None:
            find_base(self.residual.base)  # a missing base is named before a run folder is made
        if self.anchored and not self.demos:
            raise ValueError("hold_actor_steps and bc_steps need demonstrations: give --demos or a demos entry in "
                             "the YAML")
        if self.anchored and self.algo not in OFF_POLICY:
            raise ValueError(f"hold_actor_steps and bc_steps need an off-policy algorithm {OFF_POLICY}, "
                             f"not {self.algo!r}")
        if self.demos and self.pretrain_epochs > 0 and self.algo not in OFF_POLICY:
            raise ValueError(f"pretrain_epochs (behaviour cloning) needs an off-policy algorithm {OFF_POLICY}, "
                             f"not {self.algo!r}")

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> TrainConfig:
        """The settings the parsed command line (:func:`build_parser`) asks for.

        A new run: each setting from its flag if given, else the YAML entry, else :data:`DEFAULTS`.
        ``--resume``: the run's own ``config.yml``, only ``-n`` and this session's flags over it.
        """
        session = {"log_folder": Path(args.log_folder), "eval_freq": args.eval_freq, "save_freq": args.save_freq,
                   "final_eval_episodes": args.final_eval_episodes, "eval_seed": args.eval_seed,
                   "progress": not args.no_progress, "ray_address": args.ray_address}
        if args.resume:
            if args.run_id is not None:
                raise ValueError("--run-id names a new run; --resume continues an existing one: give one of them")
            return cls.from_run(args.resume, args.n_timesteps, **session)
        hp = load_hyperparams(args.algo, args.env, args.hyperparams)

        def setting(name: str, flag):
            return int(_first(flag, hp.get(name), DEFAULTS[name]))

        return cls(algo=args.algo, env_id=args.env, env_kwargs={**hp.get("env_kwargs", {}), **args.env_kwargs},
                   hyperparams=hp, n_timesteps=setting("n_timesteps", args.n_timesteps),
                   n_envs=setting("n_envs", args.n_envs), seed=args.seed, demos=args.demos or hp.get("demos"),
                   pretrain_epochs=setting("pretrain_epochs", args.pretrain_epochs),
                   eval_episodes=setting("eval_episodes", args.eval_episodes), command=portable_command(sys.argv),
                   run_id=args.run_id, **session)

    @classmethod
    def from_run(cls, run: str | Path, n_timesteps: int | None = None, **session) -> TrainConfig:
        """The settings of an existing run folder (or of its model .zip), to continue it.

        :param n_timesteps: a new total of steps (None: the run's)
        :param session: this session's settings (``eval_freq``, ...)
        :raise FileNotFoundError: the folder has no ``config.yml``
        """
        folder = Path(run)
        if folder.suffix == ".zip":
            folder = folder.parent
        path = folder / CONFIG
        if not path.exists():
            raise FileNotFoundError(f"--resume {str(run)!r}: no {CONFIG} in {str(folder)!r}")
        saved = yaml.safe_load(path.read_text())
        return cls(algo=saved["algo"], env_id=saved["env"], env_kwargs=saved["env_kwargs"],
                   hyperparams=saved["hyperparams"], n_timesteps=int(_first(n_timesteps, saved["n_timesteps"])),
                   n_envs=saved["n_envs"], seed=saved["seed"], demos=saved.get("demos"),
                   pretrain_epochs=saved["pretrain_epochs"], eval_episodes=saved["eval_episodes"],
                   command=saved.get("command", ""), resume=folder, **session)

    def run_settings(self) -> dict[str, Any]:
        """What the run is, as its ``config.yml`` holds it."""
        return {"algo": self.algo, "env": self.env_id, "env_kwargs": self.env_kwargs, "hyperparams": self.hyperparams,
                "n_timesteps": self.n_timesteps, "n_envs": self.n_envs, "seed": self.seed, "demos": self.demos,
                "pretrain_epochs": self.pretrain_epochs, "eval_episodes": self.eval_episodes, "command": self.command}

    @property
    def hold_actor_steps(self) -> int:
        """Steps the actor is held at its clone (:class:`agents.finetune.DemoAnchor`), from the YAML."""
        return int(self.hyperparams.get("hold_actor_steps", 0))

    @property
    def bc_steps(self) -> int:
        """Behaviour-cloning steps after each gradient step (:class:`agents.finetune.DemoAnchor`), from the YAML."""
        return int(self.hyperparams.get("bc_steps", 0))

    @property
    def bc_suction_loss(self) -> str:
        """How cloning fits the suction command (:data:`agents.cloning.SUCTION_LOSSES`), from the YAML."""
        from agents.cloning import SUCTION_LOSSES  # imports torch: not needed for --help

        value = self.hyperparams.get("bc_suction_loss", "mse")
        if value not in SUCTION_LOSSES:
            raise ValueError(f"bc_suction_loss must be one of {list(SUCTION_LOSSES)}, got {value!r}")
        return value

    @property
    def chain_eval(self):
        """The chained episodes and whole builds of the periodic evaluation
        (:class:`agents.callbacks.ChainEval`), from the YAML's ``chain_eval`` entry."""
        from agents.callbacks import ChainEval  # imports SB3: not needed for --help

        return ChainEval.from_yaml(self.hyperparams.get("chain_eval"))

    @property
    def dagger(self):
        """The DAgger rounds after the clone (:class:`agents.dagger.DaggerSettings`), from the YAML's ``dagger``
        entry."""
        from agents.dagger import DaggerSettings

        return DaggerSettings.from_yaml(self.hyperparams.get("dagger"))

    @property
    def expert_settings(self):
        """The scripted expert's settings for recording the demonstrations and labelling the DAgger rounds
        (:class:`agents.scripted.ExpertSettings`), from the YAML's ``expert`` entry (default: the defaults)."""
        from agents.scripted import ExpertSettings

        return ExpertSettings.from_yaml(self.hyperparams.get("expert"))

    @property
    def residual(self):
        """The residual on a frozen base that the run trains (:class:`agents.residual.ResidualSettings`), from the
        YAML's ``residual`` entry (absent: None, a policy of its own)."""
        from agents.residual import ResidualSettings

        return ResidualSettings.from_yaml(self.hyperparams.get("residual"))

    @property
    def anchored(self) -> bool:
        """Whether online training is anchored to the demonstrations."""
        return bool(self.hold_actor_steps or self.bc_steps)

    @property
    def torch_threads(self) -> int:
        """Torch threads (the YAML's, default one: two threads collapse to a quarter of the rate when anything
        else runs)."""
        return int(self.hyperparams.get("torch_threads", 1))


# -- environment and model -----------------------------------------------------------------------
def algo_kwargs(hp: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """The YAML entry as keyword arguments of the algorithm, its names turned into SB3 objects."""
    # SB3 (and torch) load only when a run starts, so --help and bad flags answer at once.
    from stable_baselines3 import HerReplayBuffer
    from stable_baselines3.common.noise import NormalActionNoise

    kwargs = {k: v for k, v in hp.items() if k not in _OWN_KEYS}
    if kwargs.get("replay_buffer_class") == "HerReplayBuffer":
        kwargs["replay_buffer_class"] = HerReplayBuffer
    if "policy_kwargs" in kwargs:
        kwargs["policy_kwargs"] = policy_kwargs(kwargs["policy_kwargs"])
    noise = kwargs.pop("noise_std", None)
    if noise is not None:
        kwargs["action_noise"] = NormalActionNoise(np.zeros(n_actions), float(noise) * np.ones(n_actions))
    return kwargs


_CLASS_KWARGS = ("features_extractor_class", "activation_fn")


def policy_kwargs(value: dict[str, Any] | str | None) -> dict[str, Any]:
    """A YAML entry's ``policy_kwargs`` as SB3 takes them.

    Two forms: a mapping whose classes are dotted names (``activation_fn: torch.nn.ReLU``), or
    rl-baselines3-zoo's string (``"dict(net_arch=dict(pi=[64], vf=[64]), activation_fn=nn.ReLU)"``),
    which the zoo's Optuna search writes and which is read here, as in the zoo, as a Python expression with
    only ``dict`` and ``nn`` (``torch.nn``) in scope, so that one entry runs under both.
    """
    if value is None:
        return {}
    if isinstance(value, str):
        from torch import nn

        try:
            value = eval(value, {"__builtins__": {}}, {"dict": dict, "nn": nn})  # as the zoo reads it
        except Exception as error:  # any fault of the expression is the YAML's
            raise ValueError(f"policy_kwargs {value!r} is not an expression of dict(...) and nn.*: {error}") from None
    if not isinstance(value, dict):
        raise ValueError(f"policy_kwargs must be a mapping or rl-zoo's 'dict(...)' string, got {value!r}")
    return {k: _import_object(v) if k in _CLASS_KWARGS and isinstance(v, str) else v for k, v in value.items()}


def _import_object(dotted: str):
    """``"package.module.Name"`` as the object it names (a YAML file names classes as strings)."""
    module, _, name = dotted.rpartition(".")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError, ValueError):
        raise ValueError(f"cannot import {dotted!r}: give it as package.module.Name") from None


def _make_in_subprocess(env_id: str, **env_kwargs):
    """``gym.make`` by a name of this module, which a ``SubprocVecEnv`` worker unpickles by importing the
    module: that import (of :mod:`jenga_gym`) registers JengaTower-v0 in the worker."""
    return gym.make(env_id, **env_kwargs)


def make_env(env_id: str, env_kwargs: dict, n_envs: int, seed: int, wrapper=None):
    """A vector environment of ``n_envs`` monitored copies (subprocesses when > 1), each wrapped by
    ``wrapper`` (a picklable callable of the env) when given."""
    from stable_baselines3.common.env_util import make_vec_env  # SB3: only when a run starts
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    return make_vec_env(partial(_make_in_subprocess, env_id), n_envs=n_envs, seed=seed, env_kwargs=env_kwargs,
                        vec_env_cls=SubprocVecEnv if n_envs > 1 else DummyVecEnv, wrapper_class=wrapper)


def _residual_training_env(env: gym.Env, base: str, settings):
    """The residual's training env on the base model at ``base`` (by a name of this module, so that a
    ``SubprocVecEnv`` worker unpickles it and loads the base itself)."""
    from agents.policies import load_model
    from agents.residual import residual_env

    return residual_env(env, load_model(base), settings)


def find_base(path: str) -> Path:
    """A residual's base model: ``path`` as given (from the working directory), else from the checkout.

    :raises FileNotFoundError: naming both places
    """
    for candidate in (Path(path), CHECKOUT_HYPERPARAMS.parent / path):
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f"residual.base {path!r}: no such model here or in {str(CHECKOUT_HYPERPARAMS.parent)!r}")


def demo_entries(demos: str | dict | list | None) -> list[str | dict]:
    """The datasets of a ``demos`` setting, one entry each (a path, or a YAML ``{path, ...}`` mapping).

    :raises ValueError: on an entry that is neither, or a mapping without a ``path``
    """
    entries = list(demos) if isinstance(demos, list | tuple) else ([demos] if demos else [])
    for entry in entries:
        if not (isinstance(entry, str) or (isinstance(entry, dict) and "path" in entry)):
            raise ValueError(f"a demos entry must be a dataset path or a mapping with a 'path', got {entry!r}")
    return entries


def recording_env_kwargs(entry: dict, env_kwargs: dict) -> dict:
    """The environment a YAML ``demos`` entry is recorded in: the training's ``env_kwargs`` with the entry's
    own ``env_kwargs`` over them (train.py and jenga-sweep record with this one rule)."""
    return {**env_kwargs, **entry.get("env_kwargs", {})}


def load_or_record_demos(demos: str | dict | list, env_kwargs: dict, ray_address: str | None = None,
                         progress: bool = True, expert_settings=None) -> list:
    """The demonstration episodes of every dataset of ``demos`` (:func:`demo_entries`), pooled; a missing one
    is recorded by the scripted expert with ``expert_settings`` (:class:`agents.scripted.ExpertSettings`)."""
    return [episode for entry in demo_entries(demos)
            for episode in _load_or_record_one(entry, env_kwargs, ray_address, progress, expert_settings)]


def _load_or_record_one(spec: str | dict, env_kwargs: dict, ray_address: str | None = None,
                        progress: bool = True, expert_settings=None) -> list:
    """The demonstration episodes of ``spec``: a dataset path, or (from the YAML) ``{path: ...,
    episodes: N, noise: S, suction_flip: P, seed: K, learner: MODEL, env_kwargs: {...}}``, the dataset
    recorded first with those settings (every episode kept, DART noise or DAgger; ``env_kwargs`` over the
    training's) when the path does not exist yet, its attempts on Ray when ``ray_address`` is given, with
    a progress bar on stderr when ``progress``."""
    # Minari and the recorder (PyBullet, the expert) only when demonstrations are used.
    from agents.dataset import load_demos
    from agents.recording import demo_settings, record_demos

    path = str(spec["path"]) if isinstance(spec, dict) else str(spec)
    if isinstance(spec, dict) and not Path(path).exists():
        record = demo_settings(spec)
        record_env = recording_env_kwargs(spec, env_kwargs)
        print(f"recording {spec['episodes']} expert episodes into {path} ({record}, env {record_env})", flush=True)
        rec = record_demos(int(spec["episodes"]), record_env, only_success=False, path_or_id=path,
                           progress=progress, ray_address=ray_address, expert_settings=expert_settings, **record)
        print(f"recorded {rec.transitions} transitions, {rec.success_rate:.0%} of the episodes successful", flush=True)
    demos = load_demos(path)
    print(f"demonstrations: {len(demos)} episodes from {path}", flush=True)
    return demos


# -- a session -----------------------------------------------------------------------------------
def start_run(config: TrainConfig) -> Path:
    """The run folder of the session: the one resumed, else a new one holding ``config.yml``."""
    if config.resume is not None:
        return config.resume
    run = next_run_folder(config.log_folder, config.algo, config.env_id, config.run_id)
    write_yaml(run / CONFIG, config.run_settings(), sort_keys=False)
    return run


class Experiment:
    """One training session of a run folder, step by step: :meth:`setup`, :meth:`learn`,
    :meth:`save`, :meth:`finish` (the last evaluation and the learning curve), :meth:`compare`;
    :meth:`run` takes them in turn.

    :param config: the session's settings
    :param run: the run folder (:func:`start_run`)
    """

    def __init__(self, config: TrainConfig, run: Path):
        self.config, self.run_folder = config, run
        self.model_path = model_file(run, config.env_id)
        self.env = None  # the training VecEnv
        self.model = None
        self.evaluator = None  # agents.callbacks.SuccessEval
        self.callbacks: list = []
        self.interrupted = False
        self._start_steps = 0
        self._learn_start = 0.0
        self._pool: list = []  # the episodes cloned so far, for DAgger rounds

    # -- set-up --
    def setup(self) -> None:
        """Seed, make the environments and the model, use the demonstrations, build the callbacks."""
        # torch and SB3 only when a run starts, so --help and bad flags answer at once.
        import torch
        from stable_baselines3.common.utils import set_random_seed

        from agents.callbacks import Checkpoint, SuccessEval  # imports SB3: not needed for --help

        config = self.config
        torch.set_num_threads(config.torch_threads)
        set_random_seed(config.seed)
        residual = config.residual
        wrapper, acting = self._residual_parts(residual) if residual is not None else (None, None)
        self.env = make_env(config.env_id, config.env_kwargs, config.n_envs, config.seed, wrapper)
        self.model = self._resumed_model() if config.resume else self._new_model()
        self.callbacks = self._demo_callbacks()
        if residual is not None:
            from agents.finetune import HoldPolicy

            self.callbacks.append(HoldPolicy(residual.hold_steps))
        self.evaluator = SuccessEval(self.run_folder, config.env_id, config.env_kwargs, config.eval_freq,
                                     config.eval_episodes, config.seed, config.chain_eval, acting)
        self.callbacks += [self.evaluator, Checkpoint(self.run_folder, config.env_id, config.save_freq)]

    def _residual_parts(self, residual):
        """A residual run's copy of its base (made at the first session), the training env's wrapper and
        the evaluation's combined policy. :return: ``(wrapper, acting)``"""
        import shutil

        from agents.policies import load_model
        from agents.residual import ResidualPolicy

        copy = self.run_folder / RESIDUAL_BASE
        if not copy.exists():
            atomic_write(copy, lambda tmp: shutil.copyfile(find_base(residual.base), tmp))
        base = load_model(copy)
        wrapper = partial(_residual_training_env, base=str(copy), settings=residual)

        def acting(model):
            return ResidualPolicy(base, model, residual.scale, residual.gate, residual.turn)

        return wrapper, acting

    def _new_model(self):
        hp = algo_kwargs(self.config.hyperparams, self.env.action_space.shape[0])
        policy = hp.pop("policy", "MultiInputPolicy")
        if "." in policy:  # a policy class of its own, e.g. agents.ensemble.EnsembleSACPolicy
            policy = _import_object(policy)
        model = algo_class(self.config.algo)(policy, self.env, seed=self.config.seed, device="cpu", verbose=0,
                                             tensorboard_log=str(self.run_folder / TENSORBOARD), **hp)
        residual = self.config.residual
        if residual is not None:  # starts as its base; every saved model loads with it (agents.policies)
            from agents.residual import zero_residual_actor

            zero_residual_actor(model, residual.log_std)
            model.residual_settings = {"base": RESIDUAL_BASE, "scale": residual.scale, "gate": residual.gate,
                                       "turn": residual.turn}
        return model

    def _resumed_model(self):
        if not self.model_path.exists():
            raise FileNotFoundError(f"--resume: no model {str(self.model_path)!r} to continue")
        model = algo_class(self.config.algo).load(str(self.model_path), env=self.env, device="cpu",
                                                  tensorboard_log=str(self.run_folder / TENSORBOARD))
        buffer = replay_buffer_file(self.model_path)
        if buffer.exists() and self.config.algo in OFF_POLICY:
            model.load_replay_buffer(str(buffer))
        print(f"resuming {self.run_folder} at {model.num_timesteps} steps", flush=True)
        return model

    def _demo_callbacks(self) -> list:
        """A new run's demonstrations seed the replay buffer and are cloned; the anchor (a resumed
        run's too) holds and anchors the actor to them. :return: the anchor callback, if any"""
        config = self.config
        # A resumed run needs them only for the anchor or DAgger rounds.
        if not config.demos or not (config.anchored or config.dagger.rounds or not config.resume):
            return []
        from agents.dataset import fit_observations, to_transitions  # Minari: only with demonstrations

        start = time.perf_counter()
        demos = load_or_record_demos(config.demos, config.env_kwargs, config.ray_address, progress=config.progress,
                                     expert_settings=config.expert_settings)
        from agents.cloning import auxiliary_labels

        auxiliary = None if config.resume else auxiliary_labels(self.model, demos)  # from the state, before the cut
        if config.dagger.rounds:
            self._pool = list(demos)  # as recorded: each round cuts the pool (and reads the state's targets)
        demos = fit_observations(demos, self.model.observation_space)  # a camera policy's, recorded with the state
        # Once, for the cloning and the anchor; a resumed run's DAgger rounds need none (a camera dataset's copy
        # is gigabytes).
        data = to_transitions(demos, next_observations=False) if config.anchored or not config.resume else None
        if not config.resume:
            self._seed_and_clone(demos, data, auxiliary)
        callbacks = [self._anchor(data)] if config.anchored else []
        if not config.resume:
            write_yaml(self.run_folder / DEMOS_TIMING,
                       {"wall_seconds": round(time.perf_counter() - start, 1),
                        "what": "recording (if the dataset was missing), replay-buffer seeding and cloning"})
        return callbacks

    def _seed_and_clone(self, demos: list, data: dict, auxiliary=None) -> None:
        """Seed the replay buffer with the demonstrations and behaviour-clone the actor on their
        transitions ``data`` (:func:`agents.dataset.to_transitions`), and its auxiliary head, if it has one,
        on ``auxiliary`` (:func:`agents.cloning.auxiliary_labels`)."""
        from agents.cloning import clone_actions, demo_labels, fill_replay_buffer  # torch, SB3 buffers

        if self.config.algo in OFF_POLICY and self.config.n_timesteps > 0:  # a clone-only run never samples it
            added = fill_replay_buffer(self.model, demos)
            print(f"replay buffer seeded with {added} demonstration transitions", flush=True)
        epochs = self.config.pretrain_epochs
        if epochs > 0:
            losses = clone_actions(self.model, data["observation"], demo_labels(data), epochs=epochs,
                                   seed=self.config.seed, auxiliary=auxiliary, progress=self.config.progress,
                                   suction_loss=self.config.bc_suction_loss)
            print(f"policy pretrained for {epochs} epochs (loss {losses[0]:.4f} -> {losses[-1]:.4f})", flush=True)

    def _anchor(self, data: dict):
        """The :class:`agents.finetune.DemoAnchor` the YAML asks for on the demonstrations' transitions."""
        # torch and SB3 callbacks: only for an anchored run.
        from agents.cloning import BehaviourCloning, demo_labels
        from agents.finetune import DemoAnchor

        return DemoAnchor(BehaviourCloning(self.model, data["observation"], demo_labels(data)),
                          self.config.hold_actor_steps, self.config.bc_steps,
                          batch_size=int(self.config.hyperparams.get("batch_size", 256)), seed=self.config.seed)

    # -- learning and saving --
    def learn(self) -> bool:
        """The DAgger rounds, if any, then train up to ``n_timesteps`` (the rounds' learner steps count toward
        it); Ctrl-C or SIGTERM stops it cleanly. :return: whether it was interrupted"""
        model = self.model
        self._start_steps = model.num_timesteps
        self._learn_start = time.perf_counter()
        try:
            with signals_interrupt():  # a kill saves like Ctrl-C
                self._dagger()
                self._learn(self.config.n_timesteps - model.num_timesteps)
        except KeyboardInterrupt:
            self.interrupted = True
            print(f"\ninterrupted at {model.num_timesteps} steps: saving", flush=True)
        return self.interrupted

    def _learn(self, remaining: int) -> None:
        if remaining > 0:
            self.model.learn(remaining, callback=self.callbacks, reset_num_timesteps=self.config.resume is None,
                             progress_bar=self.config.progress, tb_log_name=TENSORBOARD)
        else:
            self._ensure_logger()

    def _ensure_logger(self) -> None:
        """Outside learn() (a clone-only run, DAgger rounds) the evaluation still logs to TensorBoard."""
        if not hasattr(self.model, "_logger"):
            from stable_baselines3.common.logger import configure

            self.model.set_logger(configure(str(self.run_folder / TENSORBOARD / f"{TENSORBOARD}_1"), ["tensorboard"]))

    def _dagger(self) -> None:
        """The YAML's DAgger rounds not yet done (:mod:`agents.dagger`), each saved as the run's model. The
        clone is evaluated first, then the model after every round; with ``eval_freq`` 0 neither is (the
        run's one evaluation is the closing one, :meth:`finish`)."""
        from agents.dagger import actor_weights, dagger_round, restore_actor, round_datasets, rounds_done
        from agents.dataset import load_demos

        config, settings = self.config, self.config.dagger
        done = len(rounds_done(self.run_folder))
        if done >= settings.rounds:
            return
        self._ensure_logger()
        between = config.eval_freq > 0
        if between and not self.evaluator.timesteps:  # the clone the rounds start from
            self.evaluator.evaluate_at(self.model)
        for r in range(done):  # a resumed run: the rounds already recorded are in its pool
            for dataset in round_datasets(self.run_folder, r):
                self._pool.extend(load_demos(str(dataset)))
        for r in range(done, settings.rounds):
            before, steps_before = actor_weights(self.model), self.model.num_timesteps
            try:
                dagger_round(self.model, self._pool, settings, r, self.run_folder, config.env_kwargs, config.seed,
                             config.ray_address, config.progress, config.expert_settings, config.bc_suction_loss)
            except KeyboardInterrupt:
                # A round is all or nothing: what is saved is the policy before it, which a resume rounds again
                # (a half-fitted actor and the round's learner steps would be taken for a finished round).
                restore_actor(self.model, before)
                self.model.num_timesteps = steps_before
                raise
            save_model(self.model, self.model_path, with_buffer=False)
            write_progress(self.run_folder, self.model.num_timesteps)
            if between:
                self.evaluator.evaluate_at(self.model)

    def save(self) -> None:
        """The model and replay buffer, ``progress.yml`` and this session's ``timing.yml``."""
        model = self.model
        save_model(model, self.model_path)
        write_progress(self.run_folder, model.num_timesteps)
        wall = time.perf_counter() - self._learn_start
        steps = max(model.num_timesteps - self._start_steps, 0)
        write_yaml(self.run_folder / TIMING,
                   {"num_timesteps": int(model.num_timesteps), "wall_seconds_this_session": round(wall, 1),
                    "steps_per_second": round(steps / max(wall, 1e-9), 1)})
        print(f"saved {self.model_path} ({model.num_timesteps} steps, {wall:.0f} s)", flush=True)

    def close_training_env(self) -> None:
        if self.env is not None:
            self.env.close()
            self.env = None

    # -- after training --
    def finish(self) -> None:
        """The last point of the curve (unless interrupted, or already there) and ``learning_curve.png``."""
        evaluator, model = self.evaluator, self.model
        try:
            if not self.interrupted and (not evaluator.timesteps or evaluator.timesteps[-1] != model.num_timesteps):
                evaluator.evaluate_at(model)
        finally:
            self.close_evaluator()
        if (self.run_folder / EVALUATIONS).exists():
            self._learning_curve()

    def close_evaluator(self) -> None:
        if self.evaluator is not None:
            self.evaluator.close()
            self.evaluator = None

    def _learning_curve(self) -> None:
        from agents.plots import plot_learning_curve  # matplotlib: only once a run has a curve

        name = self.run_folder.parent.name.upper()
        curves = {}
        steps, successes = read_evaluations(self.run_folder)
        if steps and all(successes):  # eval_episodes 0: evaluations with no episode have no curve
            curves[f"{name}, single block"] = (steps, successes)
        for track, label in (("chain", "chained episodes, blocks placed"), ("tower", "whole builds, blocks placed")):
            steps, _ = read_evaluations(self.run_folder, track)
            if steps:
                curves[f"{name}, {label}"] = (steps, read_block_outcomes(self.run_folder, track))
        if not curves:
            return
        # The default title names single blocks: any chained track gets the general one.
        only_single = list(curves) == [f"{name}, single block"]
        title = None if only_single else f"{self.config.env_id}, periodic evaluation"
        fig = plot_learning_curve({k: (np.asarray(t), np.asarray(s)) for k, (t, s) in curves.items()},
                                  **({"title": title} if title else {}))
        atomic_write(self.run_folder / LEARNING_CURVE, lambda tmp: fig.savefig(tmp, dpi=100))

    def compare(self) -> None:
        """The closing comparison of the saved model with the scripted expert, into ``comparison/``."""
        # The evaluation loads SB3 models: only for the closing comparison.
        from agents.evaluate import evaluate, print_table, summarize, write_outputs

        config, episodes = self.config, self.config.final_eval_episodes
        print(f"evaluating the learned policy beside the scripted expert on {episodes} seeds", flush=True)
        results = evaluate([str(self.model_path), "scripted"], config.env_kwargs, episodes, seed=config.eval_seed,
                           env_id=config.env_id, progress=config.progress)
        summary = summarize(results)
        print_table(summary, title=f"{config.algo.upper()} vs scripted, {episodes} episodes")
        write_outputs(summary, results, self.run_folder / COMPARISON,
                      {"env": config.env_id, "env_kwargs": config.env_kwargs, "episodes": episodes,
                       "seed": config.eval_seed})

    def run(self) -> Path:
        """Every step in turn (no comparison after an interrupt). :return: the run folder"""
        try:
            try:
                self.setup()
                self.learn()
                self.save()
            finally:
                self.close_training_env()
            self.finish()
        finally:
            self.close_evaluator()
        if not self.interrupted and self.config.final_eval_episodes > 0:
            self.compare()
        return self.run_folder


def train(config: TrainConfig) -> Path:
    """A training session as ``config`` says. :return: the run folder"""
    return Experiment(config, start_run(config)).run()


# -- command line --------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="train.py", description="Train an SB3 agent on JengaTower-v0.")
    parser.add_argument("--algo", choices=list(ALGOS), default="sac", help="algorithm (default sac)")
    parser.add_argument("--env", default=ENV_ID, help="environment id")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments over the YAML's, e.g. action_mode:joint start_layers:5")
    parser.add_argument("-n", "--n-timesteps", type=int,
                        help="training steps (default: the YAML's; 0: the demonstrations' clone only)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-envs", type=int, help="parallel environments (subprocesses when > 1)")
    parser.add_argument("-conf", "--hyperparams",
                        help="YAML file (default hyperparams/<algo>.yml: ./hyperparams/, else the shipped one)")
    parser.add_argument("--demos",
                        help="demonstrations (from python -m agents.demos) to seed the replay buffer and pretrain")
    parser.add_argument("--pretrain-epochs", type=int,
                        help="behaviour-cloning epochs on --demos (default: the YAML's, else 0)")
    parser.add_argument("--eval-freq", type=int, default=10_000, help="evaluate every N steps (0: never)")
    parser.add_argument("--eval-episodes", type=int,
                        help="episodes per periodic evaluation (default: the YAML's, else 20)")
    parser.add_argument("--save-freq", type=int, default=10_000, help="checkpoint every N steps (0: never)")
    parser.add_argument("-f", "--log-folder", default="logs", help="runs go to <folder>/<algo>/<env>_<n>/")
    parser.add_argument("--resume", help="a run folder (or its model .zip) to continue")
    parser.add_argument("--run-id", type=int, metavar="N",
                        help="write the run to <folder>/<algo>/<env>_N (default: the next free N)")
    parser.add_argument("--final-eval-episodes", type=int, default=100,
                        help="episodes of the closing comparison with the scripted expert (0: skip)")
    parser.add_argument("--eval-seed", type=int, default=0, help="first seed of the closing comparison")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_ray_argument(parser, "the first-use recording of the demonstrations (the YAML's demos entry)")
    return parser


def train_from_argv(argv: list[str] | None = None) -> Path:
    """Train as the command line ``argv`` says (bad flags exit with 2). :return: the run folder"""
    parser = build_parser()
    args = parser.parse_args(argv)
    for name, least in (("n_timesteps", 0), ("n_envs", 1)):
        value = getattr(args, name)
        if value is not None and value < least:
            parser.error(f"--{name.replace('_', '-')} must be >= {least}, got {value}")
    for name in ("eval_freq", "save_freq", "eval_episodes", "final_eval_episodes", "pretrain_epochs"):
        if getattr(args, name) is not None and getattr(args, name) < 0:
            parser.error(f"--{name.replace('_', '-')} must be >= 0, got {getattr(args, name)}")
    if args.demos and not Path(args.demos).exists():
        parser.error(f"--demos {args.demos!r} does not exist")
    try:
        return train(TrainConfig.from_args(args))
    except (ValueError, FileNotFoundError, FileExistsError) as exc:
        parser.exit(2, f"error: {exc}\n")


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python train.py`` / ``jenga-train``. :return: the exit code, 0 (bad arguments exit with 2)"""
    if not {"-h", "--help"} & set(sys.argv[1:] if argv is None else argv):
        require("train", "training")
    train_from_argv(argv)
    return 0
