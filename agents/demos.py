"""Demonstrations of the scripted expert as a Minari dataset, to seed a replay buffer or pretrain.

``python -m agents.demos --episodes 200 --output out/demos`` records 200 successful episodes of
:class:`agents.scripted.ScriptedExpert` and prints what it wrote. Episode attempt ``i`` uses seed
``--seed + i`` and the reset options of :func:`agents.evaluate.episode_options` (with
``start_layers`` "random", attempt ``i`` starts on layer ``i mod (max + 1)``), exactly as the
evaluation runs them. A failed attempt is skipped (unless ``--all``) and recording goes on with the
next seed until N episodes are kept, or ``--max-attempts`` (default ``max(2 N, N + 20)``) is spent.

**Format**: a `Minari <https://minari.farama.org>`_ 0.5 dataset, HDF5 backend, written with
``minari.create_dataset_from_buffers`` (Minari's ``DataCollector`` would need JAX). ``--output``
(``path_or_id``) is either

- a folder path: the dataset is ``PATH/data/{metadata.json, main_data.hdf5}``; or
- a Minari dataset id ``(namespace/)name-vN`` (not starting with ``.``, ``/`` or ``~``): the dataset
  goes to Minari's local store, ``ROOT/ID/data/``, with ``ROOT`` = ``root`` / ``--root``, else
  ``$MINARI_DATASETS_PATH``, else ``~/.minari/datasets``, and ``minari.load_dataset(ID)`` opens it.

Episode ``e`` (``T`` steps; ``A`` = 5 in cartesian, 6 in joint action mode) holds:

===============================  ==========  =======  =============================================
key                              shape       dtype    content
===============================  ==========  =======  =============================================
observations/observation         (T+1, 73)   float32  o_0 (from reset) .. o_T
observations/achieved_goal       (T+1, 6)    float32  the block's (x, y, z, cos 2yaw, sin 2yaw, settled)
observations/desired_goal        (T+1, 6)    float32  its slot's (settled 1)
actions                          (T, A)      float32  a_t as executed (clipped to [-1, 1])
infos/expert_action              (T+1, A)    float32  only with ``noise``: row t+1 is the expert's action
                                                      at o_t, which a_t perturbs; row 0 is NaN
rewards                          (T,)        float64  r_t returned by step t
terminations, truncations        (T,)        bool     of step t (a kept episode ends terminated)
infos/<key>                      (T+1,)      see      the reset's info, then each step's
episode attributes               -           -        seed, options/start_layers (if set)
===============================  ==========  =======  =============================================

``infos`` keys (:data:`INFO_KEYS`): ``is_success``, ``collapsed``, ``block_settled``, ``block_held``
(bool); ``blocks_placed``, ``blocks_to_place``, ``slot``, ``start_layers`` (int64); ``tower_stood``
(int8: -1 not tested, 0 fell, 1 stood); ``block_xy_error``, ``block_z_error``, ``block_yaw_error``,
``reach_distance``, ``disturbance``, ``tower_drift``, ``sim_time`` (float64). The reward of step t
equals ``env.compute_reward(achieved_goal[t+1], desired_goal[t+1], info[t+1])``; the sparse
reward reads only the goals (the dense one also ``reach_distance``).

**Noise (DART)**: with ``--noise S`` the recording injects noise into the executed actions, as
in DART (Laskey et al., 2017, "DART: Noise Injection for Robust Imitation Learning"): each episode
draws a noise level uniform in [0, S], every executed motion component gets Gaussian noise of that
standard deviation (in action units), and the suction command flips with probability
``--suction-flip`` per step; the expert's own action is stored beside it as the label. The states
then cover the expert's recoveries from the small errors a cloned policy makes, which plain
demonstrations never show: cloning noisy demonstrations took the single-block success from
0–40% to over 90% (README, "What mattered"). Keep failed noisy episodes too (``--all``): their states are labelled
all the same.

**Loading**: :func:`load_demos` returns Minari ``EpisodeData`` objects, :func:`to_transitions`
flattens them into arrays, :func:`fill_replay_buffer` adds them to an SB3 off-policy model's
``DictReplayBuffer`` or ``HerReplayBuffer`` episode by episode, and :func:`pretrain_policy`
behaviour-clones the actor (SAC, TD3, DDPG, TQC)::

    model = SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer)
    demos = load_demos("out/demos")
    fill_replay_buffer(model, demos)
    pretrain_policy(model, demos, epochs=20)
    model.learn(100_000)
"""

from __future__ import annotations

import argparse
import inspect
import math
import os
import re
import shutil
import sys
import warnings
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import gymnasium as gym
import numpy as np

from agents.cli import EnvKwargsAction
from agents.evaluate import episode_options, run_episode

__all__ = [
    "INFO_KEYS", "NoisyPolicy", "Recording", "record_demos", "open_dataset", "load_demos", "to_transitions",
    "fill_replay_buffer", "pretrain_policy", "BehaviourCloning", "clone_actions", "demo_labels", "main",
]

DEFAULT_OUTPUT = "out/demos"
# Scalar info entries kept per step, with their stored dtype.
INFO_KEYS: dict[str, type] = {
    "is_success": np.bool_,
    "collapsed": np.bool_,
    "block_settled": np.bool_,
    "block_held": np.bool_,
    "blocks_placed": np.int64,
    "blocks_to_place": np.int64,
    "slot": np.int64,
    "start_layers": np.int64,
    "tower_stood": np.int8,
    "block_xy_error": np.float64,
    "block_z_error": np.float64,
    "block_yaw_error": np.float64,
    "reach_distance": np.float64,
    "disturbance": np.float64,
    "tower_drift": np.float64,
    "sim_time": np.float64,
}
_ID_RE = re.compile(r"(?:[-_\w][-_\w/]*[-_\w]+/)?[-_\w]+?-v\d+")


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


# -- where a dataset lives -----------------------------------------------------------------------
def _is_dataset_id(path_or_id) -> bool:
    if isinstance(path_or_id, os.PathLike):
        return False
    text = str(path_or_id)
    return not text.startswith((".", "/", "~")) and _ID_RE.fullmatch(text) is not None


@contextmanager
def _minari_root(root) -> Iterator[None]:
    """Point Minari's local store at ``root`` for the duration (None: leave it as it is)."""
    if root is None:
        yield
        return
    old = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(Path(root).expanduser().resolve())
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = old


def _path_dataset_id(path: Path) -> str:
    name = re.sub(r"[^-\w]", "_", path.name) or "demos"
    return name if re.search(r"-v\d+$", name) else f"{name}-v0"


def _is_dataset_folder(path: Path) -> bool:
    return (path / "data" / "metadata.json").is_file()


def _check_destination(path_or_id, root, overwrite: bool) -> None:
    """Fail before recording when the destination is taken."""
    from minari.storage import get_dataset_path

    if _is_dataset_id(path_or_id):
        with _minari_root(root):
            taken = get_dataset_path(str(path_or_id)).exists()
        where = f"Minari dataset {path_or_id}"
    else:
        path = Path(path_or_id).expanduser()
        taken = path.exists() and not (path.is_dir() and not any(path.iterdir()))
        if taken and overwrite and not _is_dataset_folder(path):
            raise FileExistsError(f"{path} exists and is not a demonstration dataset: not overwriting it")
        where = str(path)
    if taken and not overwrite:
        raise FileExistsError(f"{where} already exists (pass overwrite=True / --overwrite to replace it)")


def _write_dataset(path_or_id, root, overwrite: bool, buffers: list, env: gym.Env, **metadata) -> tuple[str, str]:
    """Write the episode buffers; :return: (dataset folder, dataset id)"""
    import minari
    from minari.storage import get_dataset_path

    def create(dataset_id: str):
        with warnings.catch_warnings():  # Minari warns about each metadata field left empty
            warnings.filterwarnings("ignore", category=UserWarning, module=r"minari")
            minari.create_dataset_from_buffers(dataset_id=dataset_id, buffer=buffers, env=env,
                                               data_format="hdf5", **metadata)

    if _is_dataset_id(path_or_id):
        dataset_id = str(path_or_id)
        with _minari_root(root):
            if overwrite and get_dataset_path(dataset_id).exists():
                minari.delete_dataset(dataset_id)
            create(dataset_id)
            return str(get_dataset_path(dataset_id)), dataset_id
    # A folder: build the dataset in a scratch store beside it, then move it into place.
    path = Path(path_or_id).expanduser().resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    dataset_id = _path_dataset_id(path)
    scratch = path.parent / f".{path.name}.tmp-{os.getpid()}"
    try:
        with _minari_root(scratch):
            create(dataset_id)
        if path.exists():
            if path.is_dir() and not any(path.iterdir()):
                path.rmdir()
            elif overwrite and _is_dataset_folder(path):
                shutil.rmtree(path)
            else:
                raise FileExistsError(f"{path} already exists")
        os.replace(scratch / dataset_id, path)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return str(path), dataset_id


# -- recording -----------------------------------------------------------------------------------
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


class _Recorder(gym.Wrapper):
    """Keeps the observations, executed actions, rewards, flags and infos of the current episode,
    and the labels of a :class:`NoisyPolicy` when given one."""

    def __init__(self, env: gym.Env, labels: NoisyPolicy | None = None):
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
        from minari.data_collector import EpisodeBuffer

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


def record_demos(n_episodes: int, env_kwargs: dict | None = None, seed: int = 0, action_mode: str | None = None,
                 only_success: bool = True, path_or_id: str | os.PathLike = DEFAULT_OUTPUT, progress: bool = True, *,
                 root: str | os.PathLike | None = None, max_attempts: int | None = None, overwrite: bool = False,
                 policy=None, env_id: str = "JengaTower-v0", noise: float = 0.0,
                 suction_flip: float = 0.0) -> Recording:
    """Record ``n_episodes`` episodes of the scripted expert (or ``policy``) as a Minari dataset.

    :param env_kwargs: keyword arguments of the environment (as ``--env-kwargs``)
    :param seed: seed of the first attempt; attempt ``i`` uses ``seed + i`` and the evaluation's
        reset options (:func:`agents.evaluate.episode_options`)
    :param action_mode: ``"cartesian"`` or ``"joint"``; default ``env_kwargs["action_mode"]``, else
        cartesian (giving both, different, is an error)
    :param only_success: keep only successful episodes, trying further seeds until ``n_episodes``
        are kept; False keeps the first ``n_episodes`` whatever they achieved
    :param path_or_id: a folder path, or a Minari dataset id ``(namespace/)name-vN`` (module docstring)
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
    :return: what was written
    """
    from tqdm import tqdm

    import jenga_gym  # noqa: F401  (registers the environment)
    from agents.scripted import ScriptedExpert

    if isinstance(n_episodes, bool) or not isinstance(n_episodes, (int, np.integer)) or n_episodes < 1:
        raise ValueError(f"n_episodes must be an int >= 1, got {n_episodes!r}")
    env_kwargs = dict(env_kwargs or {})
    if action_mode is not None:
        if env_kwargs.get("action_mode", action_mode) != action_mode:
            raise ValueError(f"action_mode {action_mode!r} contradicts env_kwargs action_mode {env_kwargs['action_mode']!r}")
        env_kwargs["action_mode"] = action_mode
    attempts_cap = n_episodes if not only_success else (max_attempts or max(2 * n_episodes, n_episodes + 20))
    if attempts_cap < n_episodes:
        raise ValueError(f"max_attempts ({max_attempts}) must be >= n_episodes ({n_episodes})")
    _check_destination(path_or_id, root, overwrite)

    base = gym.make(env_id, **env_kwargs)
    policy = policy if policy is not None else ScriptedExpert.for_env(base)
    try:
        noisy = NoisyPolicy(policy, noise, suction_flip) if noise or suction_flip else None  # validates both
    except ValueError:
        base.close()
        raise
    env = _Recorder(base, noisy)
    acting = noisy or policy
    buffers, seeds, attempts, successes = [], [], 0, 0
    bar = tqdm(total=n_episodes, desc="demos", unit="ep", disable=not progress, file=sys.stderr)
    try:
        while len(buffers) < n_episodes and attempts < attempts_cap:
            options = episode_options(env, env_kwargs, attempts)
            if noisy is not None:
                noisy.seed(seed + attempts)
            result = run_episode(acting, env, seed + attempts, options)
            attempts += 1
            successes += result.success
            if result.success or not only_success:
                buffers.append(env.buffer(len(buffers), result.seed, options))
                seeds.append(result.seed)
            bar.set_postfix(attempts=attempts, success=f"{successes / attempts:.0%}", refresh=False)
            bar.update(len(buffers) - bar.n)
    finally:
        bar.close()
    try:
        if not buffers:
            raise RuntimeError(f"no successful episode in {attempts} attempts: nothing written")
        if len(buffers) < n_episodes:
            warnings.warn(f"only {len(buffers)} of {n_episodes} episodes succeeded in {attempts} attempts; "
                          f"writing those", RuntimeWarning, stacklevel=2)
        name = type(policy).__name__
        if noisy is not None:
            name += f" with DART noise {noise} (suction flip {suction_flip})"
        description = (f"{env_id} demonstrations by {name}: {len(buffers)} "
                       f"{'successful ' if only_success else ''}episodes of {attempts} attempted "
                       f"(seeds {seed}..{seed + attempts - 1}, {successes} successful); env kwargs {env_kwargs}")
        path, dataset_id = _write_dataset(path_or_id, root, overwrite, buffers, env.env,  # gym.make's spec
                                          algorithm_name=name, description=description)
    finally:
        env.close()
    return Recording(path=path, dataset_id=dataset_id, episodes=len(buffers),
                     transitions=int(sum(len(b) for b in buffers)), attempts=attempts, successes=successes,
                     seeds=seeds)


# -- loading -------------------------------------------------------------------------------------
def open_dataset(path_or_id, root: str | os.PathLike | None = None):
    """The ``minari.MinariDataset`` at a folder path (or its ``data/``) or of a dataset id."""
    import minari

    if _is_dataset_id(path_or_id):
        with _minari_root(root):
            return minari.load_dataset(str(path_or_id))
    path = Path(path_or_id).expanduser()
    data = path / "data" if (path / "data").is_dir() else path
    if not (data / "metadata.json").is_file():
        raise FileNotFoundError(f"no demonstration dataset at {path} (expected {path / 'data' / 'metadata.json'})")
    return minari.MinariDataset(str(data))


def load_demos(path_or_id, root: str | os.PathLike | None = None) -> list:
    """All episodes of a dataset as Minari ``EpisodeData`` (arrays as in the module docstring)."""
    return list(open_dataset(path_or_id, root).iterate_episodes())


def _episodes(demos, root=None) -> list:
    return load_demos(demos, root) if isinstance(demos, (str, os.PathLike)) else list(demos)


def to_transitions(demos) -> dict[str, Any]:
    """Episodes (or a dataset's path or id) flattened to ``N`` transitions.

    :return: ``observation`` and ``next_observation`` (dicts of (N, d) arrays), ``action`` (N, A),
        ``reward``, ``terminated``, ``truncated`` (N,), ``info`` (dict of (N,) arrays: the info that
        came with ``next_observation``), ``episode`` (N,) the episode's index in ``demos``
    """
    episodes = _episodes(demos)
    if not episodes:
        raise ValueError("no episodes")

    def cat(parts):
        return np.concatenate(parts, axis=0)

    keys = list(episodes[0].observations)
    return {
        "observation": {k: cat([ep.observations[k][:-1] for ep in episodes]) for k in keys},
        "next_observation": {k: cat([ep.observations[k][1:] for ep in episodes]) for k in keys},
        "action": cat([ep.actions for ep in episodes]),
        "reward": cat([ep.rewards for ep in episodes]),
        "terminated": cat([ep.terminations for ep in episodes]),
        "truncated": cat([ep.truncations for ep in episodes]),
        "info": {k: cat([np.asarray(ep.infos[k])[1:] for ep in episodes]) for k in episodes[0].infos},
        "episode": cat([np.full(len(ep), i) for i, ep in enumerate(episodes)]),
    }


# -- replay buffer and behaviour cloning ---------------------------------------------------------
def fill_replay_buffer(model, demos, root: str | os.PathLike | None = None) -> int:
    """Add every transition of the demonstrations to an SB3 off-policy model's replay buffer.

    Works for ``DictReplayBuffer`` and ``HerReplayBuffer`` with one environment (``n_envs=1``).
    Episodes go in one after another, each ending with ``done=True``, and with
    ``"TimeLimit.truncated"`` in the info when it was truncated (not terminated), as SB3 stores
    them; each transition's info holds the :data:`INFO_KEYS` of its next observation.

    :param demos: episodes from :func:`load_demos`, or a dataset's path or id
    :return: transitions added
    """
    from stable_baselines3.common.buffers import DictReplayBuffer
    from stable_baselines3.her.her_replay_buffer import HerReplayBuffer

    buffer = getattr(model, "replay_buffer", None)
    if not isinstance(buffer, DictReplayBuffer):
        raise TypeError(f"the model needs a DictReplayBuffer or HerReplayBuffer, it has {type(buffer).__name__}")
    if buffer.n_envs != 1:
        raise ValueError(f"fill_replay_buffer needs a replay buffer of one environment, this one has {buffer.n_envs}")
    episodes = _episodes(demos, root)
    for ep in episodes:
        _check_shapes(ep.observations, ep.actions, {k: tuple(s) for k, s in buffer.obs_shape.items()}, buffer.action_dim)
    her = isinstance(buffer, HerReplayBuffer)
    if her:
        if (buffer._current_ep_start != buffer.pos).any():
            buffer.truncate_last_trajectory()  # close the model's own unfinished episode first
    total = sum(len(ep) for ep in episodes)
    if total > buffer.buffer_size:
        warnings.warn(f"{total} demonstration transitions overflow the replay buffer ({buffer.buffer_size}); "
                      f"the first ones are overwritten", RuntimeWarning, stacklevel=2)
    for ep in episodes:
        steps = len(ep)
        infos = {k: np.asarray(v) for k, v in ep.infos.items() if np.ndim(v) == 1}  # scalars per step, not labels
        for t in range(steps):
            last = t == steps - 1
            terminated = bool(ep.terminations[t])
            truncated = bool(ep.truncations[t]) or (last and not terminated)  # an episode always ends
            info = {k: v[t + 1].item() for k, v in infos.items()}
            if truncated and not terminated:
                info["TimeLimit.truncated"] = True
            buffer.add(
                {k: v[t][None] for k, v in ep.observations.items()},
                {k: v[t + 1][None] for k, v in ep.observations.items()},
                np.asarray(ep.actions[t])[None],
                np.array([ep.rewards[t]], dtype=np.float32),
                np.array([terminated or truncated]),
                [info],
            )
    return total


def _check_shapes(observations: dict, actions: np.ndarray, obs_shapes: dict[str, tuple], action_dim: int) -> None:
    """Demonstrations (leading time axis) must fit the model's spaces."""
    shapes = {k: tuple(v.shape[1:]) for k, v in observations.items()}
    if shapes != obs_shapes or tuple(actions.shape[1:]) != (action_dim,):
        raise ValueError(f"demonstrations of observations {shapes} and actions {tuple(actions.shape[1:])} do not fit "
                         f"the model's {obs_shapes} and ({action_dim},) (another action mode?)")


def demo_labels(data: dict[str, Any]) -> np.ndarray:
    """The actions to imitate in :func:`to_transitions` output: the expert's labels of a noisy
    (DART) recording, else the executed actions."""
    labels = data["info"].get("expert_action")
    return data["action"] if labels is None else np.asarray(labels, dtype=np.float32)


def pretrain_policy(model, demos, epochs: int = 10, batch_size: int = 256, learning_rate: float = 1e-3,
                    normalizer=None, seed: int = 0, root: str | os.PathLike | None = None,
                    exploration_std: float | None = 0.1) -> list[float]:
    """Behaviour cloning: fit the actor's deterministic action to the demonstrated ones (MSE),
    the expert's labels where the recording has them (:func:`demo_labels`).

    For SB3's SAC, TD3, DDPG and sb3-contrib's TQC (``model.policy.actor``), with a fresh Adam
    optimiser so the model's own optimiser state is untouched; TD3/DDPG's target actor is synced.

    :param demos: episodes from :func:`load_demos`, or a dataset's path or id
    :param normalizer: a ``VecNormalize`` whose ``normalize_obs`` to apply, if training uses one
    :param exploration_std: see :func:`clone_actions`
    :return: mean loss of each epoch
    """
    data = to_transitions(_episodes(demos, root))
    obs = data["observation"]
    if normalizer is not None:
        obs = normalizer.normalize_obs(obs)
    return clone_actions(model, obs, demo_labels(data), epochs, batch_size, learning_rate, seed, exploration_std)


class BehaviourCloning:
    """The behaviour-cloning loss of an off-policy SB3 actor on (observation, action) pairs.

    MSE between the actor's deterministic action and the demonstrated one; for SAC and TQC also
    ``0.1 (log_std - log(exploration_std))^2``, so that the cloned policy explores close to what
    it learned once RL takes over (an untrained SAC actor's standard deviation is about 1, noise
    enough to undo every placement).

    :param model: SAC, TD3, DDPG or TQC
    :param observations: dict of (N, ...) arrays, as the model's observation space
    :param actions: (N, A) demonstrated actions
    :param exploration_std: see above; None leaves the standard deviation alone
    """

    def __init__(self, model, observations: dict[str, np.ndarray], actions: np.ndarray,
                 exploration_std: float | None = 0.1):
        policy = model.policy
        self.actor = getattr(policy, "actor", None)
        if self.actor is None:
            raise TypeError(f"behaviour cloning needs an off-policy actor (SAC, TD3, DDPG, TQC), not {type(model).__name__}")
        _check_shapes(observations, actions, {k: tuple(s.shape) for k, s in policy.observation_space.spaces.items()},
                      int(np.prod(policy.action_space.shape)))
        self.policy, self.observations = policy, observations
        target = np.asarray(actions, dtype=np.float32)
        self.targets = policy.scale_action(target).astype(np.float32) if policy.squash_output else target
        self.stochastic = hasattr(self.actor, "get_action_dist_params") and exploration_std is not None
        if self.stochastic and not exploration_std > 0:
            raise ValueError(f"exploration_std must be > 0 or None, got {exploration_std!r}")
        self.log_std_target = math.log(exploration_std) if self.stochastic else None
        self._deterministic = ({"deterministic": True}
                               if "deterministic" in inspect.signature(self.actor.forward).parameters else {})

    def __len__(self) -> int:
        return len(self.targets)

    def loss(self, idx: np.ndarray):
        """(total loss, action MSE) on the pairs ``idx``, as torch scalars with gradients."""
        import torch as th
        import torch.nn.functional as F

        obs_t, _ = self.policy.obs_to_tensor({k: v[idx] for k, v in self.observations.items()})
        target = th.as_tensor(self.targets[idx], device=self.policy.device)
        if not self.stochastic:
            action_loss = F.mse_loss(self.actor(obs_t, **self._deterministic), target)
            return action_loss, action_loss
        mean, log_std, _ = self.actor.get_action_dist_params(obs_t)
        action_loss = F.mse_loss(th.tanh(mean), target)
        return action_loss + 0.1 * F.mse_loss(log_std, th.full_like(log_std, self.log_std_target)), action_loss

    def step(self, optimizer, idx: np.ndarray) -> float:
        """One gradient step of ``optimizer`` on the pairs ``idx``; :return: their action MSE"""
        loss, action_loss = self.loss(idx)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        return float(action_loss.item())


def clone_actions(model, observations: dict[str, np.ndarray], actions: np.ndarray, epochs: int = 10,
                  batch_size: int = 256, learning_rate: float = 1e-3, seed: int = 0,
                  exploration_std: float | None = 0.1) -> list[float]:
    """Fit the actor of an off-policy SB3 model to (observation, action) pairs
    (:class:`BehaviourCloning`), with a fresh Adam optimiser.

    The learning rate steps down to 1/3 after half the epochs and to 1/10 after three quarters:
    the last millimetres of a placement are small differences of action that a large step keeps
    jumping over.

    :return: mean action MSE of each epoch
    """
    import torch as th

    cloning = BehaviourCloning(model, observations, actions, exploration_std)
    optimizer = th.optim.Adam(cloning.actor.parameters(), lr=learning_rate)
    rng = np.random.default_rng(seed)
    n = len(cloning)
    losses = []
    model.policy.set_training_mode(True)
    try:
        for epoch in range(epochs):
            for group in optimizer.param_groups:
                group["lr"] = learning_rate * (1.0 if epoch < epochs // 2 else 1 / 3 if epoch < 3 * epochs // 4 else 0.1)
            order, total = rng.permutation(n), 0.0
            for start in range(0, n, batch_size):
                idx = order[start:start + batch_size]
                total += cloning.step(optimizer, idx) * len(idx)
            losses.append(total / n)
    finally:
        model.policy.set_training_mode(False)
    if getattr(model, "actor_target", None) is not None:
        model.actor_target.load_state_dict(cloning.actor.state_dict())
    return losses


# -- command line --------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m agents.demos", description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, required=True, help="episodes to keep")
    parser.add_argument("--output", default=DEFAULT_OUTPUT,
                        help=f"dataset folder, or a Minari dataset id namespace/name-vN (default {DEFAULT_OUTPUT})")
    parser.add_argument("--root", help="Minari's local store for a dataset id (default $MINARI_DATASETS_PATH "
                                       "or ~/.minari/datasets)")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments, e.g. blocks_per_episode:3 start_layers:0 reward_type:dense")
    parser.add_argument("--action-mode", choices=["cartesian", "joint"],
                        help="action mode (default: the env kwargs', else cartesian)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    parser.add_argument("--all", action="store_true", help="keep failed episodes too")
    parser.add_argument("--noise", type=float, default=0.0,
                        help="DART: largest per-episode std of the noise on executed motion actions (default 0)")
    parser.add_argument("--suction-flip", type=float, default=0.0,
                        help="DART: probability per step of inverting the executed suction command (default 0)")
    parser.add_argument("--max-attempts", type=int, help="episodes to try at most (default max(2 N, N + 20))")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing dataset")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def main(argv: list[str] | None = None) -> Recording:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    if args.max_attempts is not None and args.max_attempts < args.episodes:
        parser.error(f"--max-attempts must be >= --episodes, got {args.max_attempts}")
    try:
        rec = record_demos(args.episodes, args.env_kwargs, args.seed, args.action_mode, only_success=not args.all,
                           path_or_id=args.output, progress=not args.no_progress, root=args.root,
                           max_attempts=args.max_attempts, overwrite=args.overwrite, noise=args.noise,
                           suction_flip=args.suction_flip)
    except (ValueError, FileExistsError, RuntimeError) as exc:
        parser.exit(2, f"error: {exc}\n")
    kept = "successful episodes" if not args.all else "episodes"
    print(f"wrote {rec.episodes} {kept} ({rec.transitions} transitions) to {rec.path} (dataset id {rec.dataset_id})")
    print(f"recording: {rec.successes}/{rec.attempts} episodes successful ({rec.success_rate:.1%}), "
          f"seeds {args.seed}..{args.seed + rec.attempts - 1}")
    return rec


if __name__ == "__main__":
    main()
