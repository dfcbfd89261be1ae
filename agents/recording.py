"""Recording demonstrations of the scripted expert, plain or with DART noise, as a Minari dataset.

:func:`record_demos` runs :class:`agents.scripted.ScriptedExpert` (or any policy with SB3's
``predict``) and writes what it kept with :func:`agents.dataset.write_dataset` (the format is in
:mod:`agents.dataset`). Episode attempt ``i`` uses seed ``seed + i`` and the reset options of
:func:`agents.rollout.episode_options` (with ``start_layers`` "random", attempt ``i`` starts on
layer ``i mod (max + 1)``), exactly as the evaluation runs them; each kept episode's seed and reset
options are its Minari episode metadata (:func:`agents.dataset.episode_metadata`). A failed attempt is skipped
(unless ``only_success=False``, ``--all``) and recording goes on with the next seed until N
episodes are kept, or ``max_attempts`` (default ``max(2 N, N + 20)``) is spent.

**Noise (DART)**: with ``noise=S`` (``--noise S``) the recording injects noise into the executed
actions, as in DART (Laskey et al., 2017, "DART: Noise Injection for Robust Imitation Learning"):
each episode draws a noise level uniform in [0, S], every executed motion component gets Gaussian
noise of that standard deviation (in action units), and the suction command flips with probability
``suction_flip`` (``--suction-flip``) per step; the expert's own action is stored beside it as the
label (``infos/expert_action``). The states then cover the expert's recoveries from the small
errors a cloned policy makes, which plain demonstrations never show: cloning noisy demonstrations
took the single-block success from 0–40% to over 90% (README, "What mattered"). Keep failed noisy
episodes too (``only_success=False``, ``--all``): their states are labelled all the same.

**DAgger** (``learner=MODEL``, ``--learner MODEL``; Ross et al., 2011, "A Reduction of Imitation Learning
and Structured Prediction to No-Regret Online Learning"): a trained model acts and the expert labels every
state it visits (``infos/expert_action``), so the data hold the states the learner itself reaches, where it
drifts from the expert, and what the expert would do there. Without noise: the learner acts as it would
when evaluated.

**On Ray** (``ray_address``, ``--ray-address``; :mod:`agents.distributed`) the attempts are Ray tasks of one
CPU each, mapped in batches: as many attempts as episodes are still missing (more when some have failed, by
the success rate so far), until N are kept. The kept episodes are the first N in attempt order and the
attempts counted end at the N-th kept one, so the dataset is the serial recording's, array for array; a
batch's later attempts are dropped. Each Ray worker keeps its environment and expert across its attempts.
A ``policy`` given is sent to every attempt as it is: one that keeps state from episode to episode starts
each attempt afresh there.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import jenga_gym  # noqa: F401  (registers the environment)
from agents.distributed import WorkerCache, check_ray_address, ray_map, ray_runtime
from agents.inference import lean
from agents.policies import load_policy
from agents.rollout import episode_options, run_episode
from agents.scripted import ExpertSettings, ScriptedExpert
from jenga_gym import ENV_ID
from jenga_gym.extras import require
from jenga_gym.validation import is_int_in

__all__ = ["DEFAULT_OUTPUT", "DEMO_SETTINGS", "LearnerActs", "NoisyPolicy", "Recording", "demo_settings",
           "record_demos"]

DEFAULT_OUTPUT = "out/demos"
# The recording settings a YAML demos entry may give: record_demos' keyword arguments, and (dashed) the flags
# of python -m agents.demos. demo_settings turns either into record_demos' keyword arguments.
DEMO_SETTINGS = ("noise", "suction_flip", "seed", "learner", "takeover_after")


def demo_settings(source: Mapping[str, Any] | argparse.Namespace) -> dict[str, Any]:
    """The :data:`DEMO_SETTINGS` that ``source`` gives, as :func:`record_demos` keyword arguments.

    :param source: a YAML ``demos:`` entry (a mapping: the keys it has), or the parsed flags of
        ``python -m agents.demos`` (``--noise``, ``--suction-flip``, ``--seed``, ``--learner``,
        ``--takeover-after``: those not None)
    :return: ``{setting: value}``, in :data:`DEMO_SETTINGS` order; a setting not given is left out, so it
        takes :func:`record_demos`' default
    """
    if isinstance(source, argparse.Namespace):
        given = {k: getattr(source, k) for k in DEMO_SETTINGS if getattr(source, k, None) is not None}
    elif isinstance(source, Mapping):
        given = {k: source[k] for k in DEMO_SETTINGS if k in source}
    else:
        raise TypeError(f"demo settings come from a demos entry (a mapping) or parsed flags, got {source!r}")
    return given


@dataclass
class Recording:
    """What :func:`record_demos` wrote."""

    path: str  # the dataset's folder (holding data/)
    dataset_id: str  # the id in its metadata
    episodes: int  # kept
    transitions: int  # steps of the kept episodes
    attempts: int  # episodes run
    successes: int  # of the attempts
    seeds: list[int] = field(default_factory=list)  # of the kept episodes

    @property
    def success_rate(self) -> float:
        """Share of the attempted episodes that succeeded."""
        return self.successes / self.attempts if self.attempts else 0.0


class NoisyPolicy:
    """A policy whose executed actions are perturbed, keeping its own action as the label (DART).

    :param policy: the labelling policy (SB3's ``predict``), normally the scripted expert
    :param noise: largest per-episode standard deviation of the Gaussian noise on the motion
        components (action units, before clipping to [-1, 1])
    :param suction_flip: probability per step of inverting the suction command (the last component)
    """

    def __init__(self, policy, noise: float, suction_flip: float = 0.0):
        if not (np.isfinite(noise) and noise >= 0.0):
            raise ValueError(f"noise must be a finite number >= 0, got {noise!r}")
        if not 0.0 <= suction_flip <= 1.0:
            raise ValueError(f"suction_flip must be a probability in [0, 1], got {suction_flip!r}")
        self.policy, self.noise, self.suction_flip = policy, float(noise), float(suction_flip)
        self.label: np.ndarray | None = None
        self.seed(0)

    def seed(self, seed: int) -> None:
        """Start an episode: a fresh noise stream and noise level from ``seed``."""
        self._rng = np.random.default_rng(seed)
        self.level = self.noise * self._rng.uniform()

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        label, state = self.policy.predict(observation, state, episode_start, deterministic)
        self.label = np.asarray(label, dtype=np.float32)
        action = self.label.copy()
        action[..., :-1] = np.clip(action[..., :-1] + self._rng.normal(0.0, self.level, action[..., :-1].shape), -1, 1)
        if self._rng.uniform() < self.suction_flip:
            action[..., -1] = -action[..., -1]
        return action, state


class LearnerActs:
    """DAgger: the learner's action is executed, the expert's is kept as the label.

    With ``takeover_after`` N, a learner that has not placed a block for N steps hands over to the expert
    until the next placement (the goal, ``desired_goal``, moves on): a stall then costs N steps of data, not
    the rest of the episode, and the build goes on to the states of its later layers. The labels are the
    expert's throughout.

    :param learner: the acting policy (SB3's ``predict``), e.g. a cloned model
    :param expert: the labelling policy, normally the scripted expert
    :param takeover_after: steps without a placement before the expert acts (0: never)
    """

    def __init__(self, learner, expert, takeover_after: int = 0):
        if not is_int_in(takeover_after, 0):
            raise ValueError(f"takeover_after must be an int >= 0 (0: never), got {takeover_after!r}")
        self.learner, self.expert, self.takeover_after = lean(learner), expert, int(takeover_after)
        self.label: np.ndarray | None = None
        self.seed(0)

    def seed(self, seed: int) -> None:
        """Start an episode (both policies act deterministically: nothing to draw)."""
        self._goal, self._since_placed = None, 0

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        label, _ = self.expert.predict(observation, None, episode_start, True)
        self.label = np.asarray(label, dtype=np.float32)
        goal = np.asarray(observation["desired_goal"])
        if self._goal is None or not np.array_equal(goal, self._goal):  # a new block's slot: placed
            self._goal, self._since_placed = goal.copy(), 0
        self._since_placed += 1
        if self.takeover_after and self._since_placed > self.takeover_after:
            return self.label.copy(), state
        return self.learner.predict(observation, state, episode_start, True)


def _labeller(policy, noise: float, suction_flip: float, learner,
              takeover_after: int = 0) -> NoisyPolicy | LearnerActs | None:
    """What acts and keeps ``policy``'s labels: the ``learner`` (DAgger), DART noise, or None (``policy``
    acts unlabelled)."""
    if learner is not None:
        if noise or suction_flip:
            raise ValueError(f"a learner (DAgger) acts as it is: give no noise ({noise}) or suction_flip "
                             f"({suction_flip}) with it")
        return LearnerActs(learner, policy, takeover_after)
    if takeover_after:
        raise ValueError(f"takeover_after ({takeover_after}) is for a learner (DAgger): give learner too")
    return NoisyPolicy(policy, noise, suction_flip) if noise or suction_flip else None  # validates both


class _Recorder(gym.Wrapper):
    """Keeps the observations, executed actions, rewards, flags and infos of the current episode,
    and the labels of a :class:`NoisyPolicy` or :class:`LearnerActs` when given one."""

    def __init__(self, env: gym.Env, labels: NoisyPolicy | LearnerActs | None = None):
        super().__init__(env)
        self.labels = labels

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.observations, self.infos = [obs], [info]
        self.actions, self.rewards, self.terminations, self.truncations = [], [], [], []
        self.expert_actions = [np.full(self.action_space.shape, np.nan, dtype=np.float32)]
        return obs, info

    def step(self, action):
        space = self.action_space
        executed = np.clip(np.asarray(action, dtype=space.dtype), space.low, space.high)
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.observations.append(obs)
        self.actions.append(executed)
        if self.labels is not None:
            self.expert_actions.append(self.labels.label)
        self.rewards.append(reward)
        self.terminations.append(terminated)
        self.truncations.append(truncated)
        self.infos.append(info)
        return obs, reward, terminated, truncated, info

    def buffer(self, episode_id: int, seed: int, options: dict | None):
        """The current episode as a Minari ``EpisodeBuffer`` (the arrays of :mod:`agents.dataset`)."""
        from minari.data_collector import EpisodeBuffer  # Minari (the train extra) only once episodes are kept

        from agents.dataset import INFO_KEYS

        def info_value(info: dict, key: str):
            value = info[key]
            if key == "tower_stood":
                return -1 if value is None else int(bool(value))
            return value

        keys = self.observations[0].keys()
        infos = {k: np.asarray([info_value(i, k) for i in self.infos], dtype=dtype) for k, dtype in INFO_KEYS.items()}
        if self.labels is not None:
            infos["expert_action"] = np.stack(self.expert_actions)
        return EpisodeBuffer(
            id=episode_id, seed=seed, options=options,
            observations={k: np.stack([o[k] for o in self.observations]) for k in keys},
            actions=np.stack(self.actions),
            rewards=np.asarray(self.rewards, dtype=np.float64),
            terminations=np.asarray(self.terminations, dtype=bool),
            truncations=np.asarray(self.truncations, dtype=bool),
            infos=infos,
        )


def _attempt(env: _Recorder, acting, labeller: NoisyPolicy | LearnerActs | None, env_kwargs: dict,
             seed: int, index: int):
    """Attempt ``index`` of a recording: seed ``seed + index``, the evaluation's reset options of episode
    ``index``, a fresh noise stream. :return: (its :class:`agents.rollout.EpisodeResult`, its reset options)"""
    options = episode_options(env, env_kwargs, index)
    if labeller is not None:
        labeller.seed(seed + index)
    return run_episode(acting, env, seed + index, options), options


@dataclass(frozen=True)
class _AttemptSpec:
    """What every attempt of one recording shares, sent with each of its Ray tasks."""

    env_id: str
    env_kwargs: dict[str, Any]
    seed: int
    only_success: bool
    noise: float
    suction_flip: float
    policy: Any = None  # None: the scripted expert, made once per worker
    learner: str | None = None  # DAgger: a model file, loaded once per worker
    takeover_after: int = 0
    expert_settings: ExpertSettings | None = None  # of the scripted expert that acts or labels


_WORKER = WorkerCache()  # a Ray worker's environment and expert, reused across its attempts


def _record_attempt(task: tuple[_AttemptSpec, int]) -> tuple[bool, Any]:
    """One attempt as a Ray task. :return: (success, its ``EpisodeBuffer`` without an id, or None when it
    is not kept)"""

    spec, index = task
    key = (spec.env_id, json.dumps(spec.env_kwargs, sort_keys=True, default=repr), repr(spec.expert_settings))

    def make() -> dict:
        base = gym.make(spec.env_id, **spec.env_kwargs)
        return {"env": _Recorder(base), "expert": ScriptedExpert.for_env(base, spec.expert_settings)}

    kept = _WORKER.get(key, make)
    env = kept["env"]
    if spec.learner is not None and kept.get("learner_file") != spec.learner:
        kept.update(learner_file=spec.learner, learner=load_policy(spec.learner, env.env))
    policy = spec.policy if spec.policy is not None else kept["expert"]
    labeller = _labeller(policy, spec.noise, spec.suction_flip, kept.get("learner") if spec.learner else None,
                      spec.takeover_after)
    env.labels = labeller
    result, options = _attempt(env, labeller or policy, labeller, spec.env_kwargs, spec.seed, index)
    keep = result.success or not spec.only_success
    return bool(result.success), env.buffer(None, result.seed, options) if keep else None


def _record_on_ray(spec: _AttemptSpec, n_episodes: int, attempts_cap: int, address: str, progress: bool):
    """The attempts as Ray tasks, in batches (module docstring). :return: (buffers, seeds, attempts, successes)"""

    buffers, seeds, attempts, successes = [], [], 0, 0
    with ray_runtime(address):  # one runtime for every batch
        while len(buffers) < n_episodes and attempts < attempts_cap:
            missing = n_episodes - len(buffers)
            rate = successes / attempts if attempts else 1.0
            batch = min(attempts_cap - attempts, max(missing, math.ceil(missing / max(rate, 0.1))))
            first = attempts
            outcomes = ray_map(_record_attempt, [(spec, i) for i in range(first, first + batch)], address,
                               desc=f"demo attempts {first}..{first + batch - 1}", progress=progress)
            for index, (success, buffer) in enumerate(outcomes, start=first):
                if len(buffers) == n_episodes:  # the serial recording would have stopped here
                    break
                attempts += 1
                successes += success
                if buffer is not None:
                    buffers.append(replace(buffer, id=len(buffers)))
                    seeds.append(spec.seed + index)
    return buffers, seeds, attempts, successes


def _record_serially(env: _Recorder, policy, labels, env_kwargs: dict, seed: int, only_success: bool,
                     n_episodes: int, attempts_cap: int, progress: bool):
    """The attempts one after another in this process, until ``n_episodes`` are kept or ``attempts_cap`` tried.

    :param policy: what acts; ``labels`` (or None) what labels each step (:func:`_labeller`)
    :return: (buffers, seeds, attempts, successes), as :func:`_record_on_ray` gives them
    """
    buffers, seeds, attempts, successes = [], [], 0, 0
    bar = tqdm(total=n_episodes, desc="demos", unit="ep", disable=not progress, file=sys.stderr)
    try:
        while len(buffers) < n_episodes and attempts < attempts_cap:
            result, options = _attempt(env, policy, labels, env_kwargs, seed, attempts)
            attempts += 1
            successes += result.success
            if result.success or not only_success:
                buffers.append(env.buffer(len(buffers), result.seed, options))
                seeds.append(result.seed)
            bar.set_postfix(attempts=attempts, success=f"{successes / attempts:.0%}", refresh=False)
            bar.update(len(buffers) - bar.n)
    finally:
        bar.close()
    return buffers, seeds, attempts, successes


def record_demos(n_episodes: int, env_kwargs: dict | None = None, seed: int = 0, action_mode: str | None = None,
                 only_success: bool = True, path_or_id: str | os.PathLike = DEFAULT_OUTPUT, progress: bool = True, *,
                 root: str | os.PathLike | None = None, max_attempts: int | None = None, overwrite: bool = False,
                 policy=None, env_id: str = ENV_ID, noise: float = 0.0,
                 suction_flip: float = 0.0, ray_address: str | None = None,
                 learner: str | os.PathLike | None = None, takeover_after: int = 0,
                 dataset_id: str | None = None, expert_settings: ExpertSettings | None = None) -> Recording:
    """Record ``n_episodes`` episodes of the scripted expert (or ``policy``) as a Minari dataset.

    :param env_kwargs: keyword arguments of the environment (as ``--env-kwargs``)
    :param seed: seed of the first attempt; attempt ``i`` uses ``seed + i`` and the evaluation's
        reset options (:func:`agents.rollout.episode_options`)
    :param action_mode: ``"cartesian"`` or ``"joint"``; default ``env_kwargs["action_mode"]``, else
        cartesian (giving both, different, is an error)
    :param only_success: keep only successful episodes, trying further seeds until ``n_episodes``
        are kept; False keeps the first ``n_episodes`` whatever they achieved
    :param path_or_id: a folder path, or a Minari dataset id ``(namespace/)name-vN``
        (:mod:`agents.dataset`)
    :param dataset_id: the id of a dataset written to a folder (default from the folder's name:
        ``out/demos/dart_cartesian_chain6`` is ``jenga/dart-cartesian-chain6-v0``; :mod:`agents.dataset`)
    :param progress: show a progress bar on stderr
    :param root: Minari's local store for a dataset id (default ``$MINARI_DATASETS_PATH`` or
        ``~/.minari/datasets``); unused for a folder path
    :param max_attempts: episodes to try at most (default ``max(2 n, n + 20)``); fewer than
        ``n_episodes`` kept by then gives a warning and writes what was kept
    :param overwrite: replace an existing dataset at the destination
    :param policy: an object with SB3's ``predict(obs, deterministic=True)``; default the expert
    :param noise: DART noise (module docstring): the largest per-episode standard deviation of the
        Gaussian noise added to the executed motion components; 0 records the policy as it acts
    :param suction_flip: with ``noise``, the probability per step of inverting the suction command
    :param learner: DAgger (module docstring): a saved SB3 model that acts, ``policy`` labelling each
        state; not with ``noise`` or ``suction_flip``
    :param takeover_after: with ``learner``, the expert acts after this many steps without a placement, until
        the next one (:class:`LearnerActs`; 0: never)
    :param expert_settings: the scripted expert's settings (default ``ExpertSettings()``); not with ``policy``
    :param ray_address: run the attempts as Ray tasks there (an :func:`agents.distributed.check_ray_address`
        value; module docstring); the same dataset as without
    :return: what was written (``seeds``: each kept episode's reset seed, also in its episode metadata,
        :func:`agents.dataset.episode_seeds`)
    :raise ValueError: a bad setting, e.g. ``dataset_id`` not a Minari dataset id (before anything runs)
    :raise agents.distributed.TaskError: with ``ray_address``, an attempt raised (nothing is written)
    """
    if not is_int_in(n_episodes, 1):
        raise ValueError(f"n_episodes must be an int >= 1, got {n_episodes!r}")
    env_kwargs = dict(env_kwargs or {})
    if action_mode is not None:
        if env_kwargs.get("action_mode", action_mode) != action_mode:
            raise ValueError(f"action_mode {action_mode!r} contradicts env_kwargs action_mode "
                             f"{env_kwargs['action_mode']!r}")
        env_kwargs["action_mode"] = action_mode
    attempts_cap = n_episodes if not only_success else (max_attempts or max(2 * n_episodes, n_episodes + 20))
    if attempts_cap < n_episodes:
        raise ValueError(f"max_attempts ({max_attempts}) must be >= n_episodes ({n_episodes})")
    if expert_settings is not None and not isinstance(expert_settings, ExpertSettings):
        raise TypeError(f"expert_settings must be ExpertSettings or None, got {type(expert_settings).__name__}")
    if expert_settings is not None and policy is not None:
        raise ValueError("expert_settings configure the scripted expert: give them without a policy")
    if ray_address is not None:

        ray_address = check_ray_address(ray_address)
    require("train", "recording demonstrations (a Minari dataset)")
    from agents.dataset import check_destination, dataset_id_for, write_dataset

    dataset_id = dataset_id_for(path_or_id, dataset_id)
    check_destination(path_or_id, root, overwrite)

    given = policy
    learner = None if learner is None else os.path.abspath(learner)  # Ray workers may start elsewhere
    base = gym.make(env_id, **env_kwargs)
    policy = policy if policy is not None else ScriptedExpert.for_env(base, expert_settings)
    try:
        labeller = _labeller(policy, noise, suction_flip, None if learner is None else load_policy(learner, base),
                          takeover_after)
    except (ValueError, FileNotFoundError):
        base.close()
        raise
    env = _Recorder(base, labeller)
    try:
        if ray_address is not None:
            spec = _AttemptSpec(env_id=env_id, env_kwargs=env_kwargs, seed=seed, only_success=only_success,
                                noise=noise, suction_flip=suction_flip, policy=given, learner=learner,
                                takeover_after=takeover_after, expert_settings=expert_settings)
            buffers, seeds, attempts, successes = _record_on_ray(spec, n_episodes, attempts_cap, ray_address,
                                                                 progress)
        else:
            buffers, seeds, attempts, successes = _record_serially(env, labeller or policy, labeller, env_kwargs, seed,
                                                                   only_success, n_episodes, attempts_cap, progress)
    except BaseException:
        env.close()
        raise
    try:
        if not buffers:
            raise RuntimeError(f"no successful episode in {attempts} attempts: nothing written")
        if len(buffers) < n_episodes:
            warnings.warn(f"only {len(buffers)} of {n_episodes} episodes succeeded in {attempts} attempts; "
                          f"writing those", RuntimeWarning, stacklevel=2)
        name = type(policy).__name__
        if learner is not None:
            name += f" labelling the states of {learner} (DAgger"
            name += f", taking over after {takeover_after} steps without a placement)" if takeover_after else ")"
        elif labeller is not None:
            name += f" with DART noise {noise} (suction flip {suction_flip})"
        description = (f"{env_id} demonstrations by {name}: {len(buffers)} "
                       f"{'successful ' if only_success else ''}episodes of {attempts} attempted "
                       f"(seeds {seed}..{seed + attempts - 1}, {successes} successful); env kwargs {env_kwargs}")
        path, dataset_id = write_dataset(path_or_id, root, overwrite, buffers, env.env,  # gym.make's spec
                                         dataset_id=dataset_id, algorithm_name=name, description=description)
    finally:
        env.close()
    return Recording(path=path, dataset_id=dataset_id, episodes=len(buffers),
                     transitions=int(sum(len(b) for b in buffers)), attempts=attempts, successes=successes,
                     seeds=seeds)
