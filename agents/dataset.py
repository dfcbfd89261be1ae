"""Demonstrations as a Minari dataset: where one lives, writing, opening, loading and flattening.

**Format**: a `Minari <https://minari.farama.org>`_ 0.5 dataset, HDF5 backend, written with
``minari.create_dataset_from_buffers`` (Minari's ``DataCollector`` would need JAX). ``path_or_id``
(``--output`` of ``python -m agents.demos``) is either

- a folder path: the dataset is ``PATH/data/{metadata.json, main_data.hdf5}``; or
- a Minari dataset id ``(namespace/)name-vN`` (not starting with ``.``, ``/`` or ``~``): the dataset
  goes to Minari's local store, ``ROOT/ID/data/``, with ``ROOT`` = ``root`` / ``--root``, else
  ``$MINARI_DATASETS_PATH``, else ``~/.minari/datasets``, and ``minari.load_dataset(ID)`` opens it.

**Dataset id** (the ``dataset_id`` of ``metadata.json``): for a folder, Minari's ``namespace/name-vN``
made from the folder's name (:func:`folder_dataset_id`): namespace ``jenga``, the name with ``_`` (and
anything but letters, digits and ``-``) as ``-``, version 0 unless the name ends in ``-vN``;
``out/demos/dart_cartesian_chain6`` is ``jenga/dart-cartesian-chain6-v0``. ``dataset_id``
(``--dataset-id``) gives another (:func:`check_dataset_id`). The folder opens with
``minari.MinariDataset(PATH/data)`` (:func:`open_dataset`), or, copied to ``ROOT/ID``, with
``minari.load_dataset(ID)``; ``recover_environment()`` makes the environment it was recorded in.

Episode ``e`` (``T`` steps; ``A`` = 5 in cartesian, 6 in joint action mode) holds:

===============================  ==========  =======  =============================================
key                              shape       dtype    content
===============================  ==========  =======  =============================================
observations/observation         (T+1, 73)   float32  o_0 (from reset) .. o_T
observations/achieved_goal       (T+1, 6)    float32  the block's (x, y, z, cos 2yaw, sin 2yaw, settled)
observations/desired_goal        (T+1, 6)    float32  its slot's (settled 1)
actions                          (T, A)      float32  a_t as executed (clipped to [-1, 1])
infos/expert_action              (T+1, A)    float32  only with DART ``noise``: row t+1 is the expert's
                                                      action at o_t, which a_t perturbs; row 0 is NaN
rewards                          (T,)        float64  r_t returned by step t
terminations, truncations        (T,)        bool     of step t (a kept episode ends terminated)
infos/<key>                      (T+1,)      see      the reset's info, then each step's
episode metadata                 -           -        ``seed`` (the reset's), ``options`` (the reset
                                                      options, if any: ``start_layers``), ``id``,
                                                      ``total_steps``
===============================  ==========  =======  =============================================

``infos`` keys (:data:`INFO_KEYS`): ``is_success``, ``collapsed``, ``block_settled``, ``block_held``
(bool); ``blocks_placed``, ``blocks_to_place``, ``slot``, ``start_layers`` (int64); ``tower_stood``
(int8: -1 not tested, 0 fell, 1 stood); ``block_xy_error``, ``block_z_error``, ``block_yaw_error``,
``reach_distance``, ``disturbance``, ``tower_drift``, ``sim_time`` (float64). The reward of step t
equals ``env.compute_reward(achieved_goal[t+1], desired_goal[t+1], info[t+1])``; the sparse
reward reads only the goals (the dense one also ``reach_distance``).

The episodes are recorded by :mod:`agents.recording`; :func:`load_demos` returns them as Minari
``EpisodeData`` objects and :func:`to_transitions` flattens them into arrays. ``EpisodeData`` holds no
seed: :func:`episode_metadata` (Minari's ``storage.get_episode_metadata``) and :func:`episode_seeds` read
the episode metadata, so that ``env.reset(seed=m["seed"], options=m.get("options"))`` starts episode ``m``
again.
"""

from __future__ import annotations

import os
import re
import shutil
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import gymnasium as gym
import minari
import numpy as np
from minari.dataset.minari_dataset import parse_dataset_id
from minari.storage import get_dataset_path

__all__ = ["INFO_KEYS", "NAMESPACE", "is_dataset_id", "check_dataset_id", "folder_dataset_id", "dataset_id_for",
           "check_destination", "write_dataset", "open_dataset", "load_demos", "episode_metadata", "episode_seeds",
           "as_episodes", "fit_observations", "to_transitions"]

NAMESPACE = "jenga"  # of the dataset id of a folder (module docstring)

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


# -- where a dataset lives -----------------------------------------------------------------------
def is_dataset_id(path_or_id: str | os.PathLike) -> bool:
    """Whether ``path_or_id`` names a dataset of Minari's local store rather than a folder (module docstring)."""
    if isinstance(path_or_id, os.PathLike):
        return False
    text = str(path_or_id)
    return not text.startswith((".", "/", "~")) and _ID_RE.fullmatch(text) is not None


@contextmanager
def _minari_root(root: str | os.PathLike | None) -> Iterator[None]:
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


def check_dataset_id(dataset_id: str) -> str:
    """``dataset_id`` if it is a Minari dataset id ``(namespace/)name-vN`` (Minari's own parser decides).

    :raise ValueError: it is not, naming it
    """
    text = str(dataset_id)
    try:
        parse_dataset_id(text)  # TypeError: no -vN (Minari's parser needs the version)
    except (ValueError, TypeError):
        raise ValueError(f"dataset id {text!r} is not a Minari dataset id: expected (namespace/)name-vN with a "
                         f"namespace of two or more characters from letters, digits, '-', '_' and '/', a name of "
                         f"letters, digits, '-' and '_', and a version N, e.g. {NAMESPACE}/dart-cartesian-chain6-v0"
                         ) from None
    return text


def folder_dataset_id(path: str | os.PathLike) -> str:
    """The dataset id of a dataset written to the folder ``path`` (module docstring):
    ``out/demos/dart_cartesian_chain6`` gives ``jenga/dart-cartesian-chain6-v0``."""
    name = re.sub(r"(?:[^-\w]|_)+", "-", Path(path).name).strip("-") or "demos"
    return check_dataset_id(f"{NAMESPACE}/{name}" + ("" if re.search(r"-v\d+$", name) else "-v0"))


def dataset_id_for(path_or_id: str | os.PathLike, dataset_id: str | None = None) -> str:
    """The id a dataset written to ``path_or_id`` gets: ``path_or_id`` itself when it is an id, else
    ``dataset_id`` when given, else :func:`folder_dataset_id`.

    :raise ValueError: ``dataset_id`` is not a Minari dataset id, or differs from the id ``path_or_id``
    """
    if dataset_id is not None:
        check_dataset_id(dataset_id)
    if is_dataset_id(path_or_id):
        if dataset_id is not None and dataset_id != str(path_or_id):
            raise ValueError(f"dataset id {dataset_id!r} contradicts the destination, the Minari dataset id "
                             f"{str(path_or_id)!r}: give one of them")
        return check_dataset_id(str(path_or_id))
    return dataset_id if dataset_id is not None else folder_dataset_id(Path(path_or_id).expanduser().resolve())


def _is_dataset_folder(path: Path) -> bool:
    return (path / "data" / "metadata.json").is_file()


# -- writing -------------------------------------------------------------------------------------
def check_destination(path_or_id: str | os.PathLike, root: str | os.PathLike | None, overwrite: bool) -> None:
    """Fail before recording when the destination is taken.

    :raise FileExistsError: something is there and ``overwrite`` is False, or it is a folder that
        is not a demonstration dataset (never overwritten)
    """
    if is_dataset_id(path_or_id):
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


def write_dataset(path_or_id: str | os.PathLike, root: str | os.PathLike | None, overwrite: bool, buffers: list,
                  env: gym.Env, dataset_id: str | None = None, **metadata) -> tuple[str, str]:
    """Write Minari ``EpisodeBuffer`` s as a dataset (a folder is built beside its place, then moved in).

    :param env: the environment they were recorded in (its spec goes into the metadata)
    :param dataset_id: the dataset's id for a folder (default :func:`folder_dataset_id`; :func:`dataset_id_for`)
    :param metadata: further ``minari.create_dataset_from_buffers`` arguments (``algorithm_name``, ...)
    :return: (dataset folder, dataset id)
    """

    def create(dataset_id: str):
        with warnings.catch_warnings():  # Minari warns about each metadata field left empty
            warnings.filterwarnings("ignore", category=UserWarning, module=r"minari")
            minari.create_dataset_from_buffers(dataset_id=dataset_id, buffer=buffers, env=env,
                                               data_format="hdf5", **metadata)

    dataset_id = dataset_id_for(path_or_id, dataset_id)
    if is_dataset_id(path_or_id):
        with _minari_root(root):
            if overwrite and get_dataset_path(dataset_id).exists():
                minari.delete_dataset(dataset_id)
            create(dataset_id)
            return str(get_dataset_path(dataset_id)), dataset_id
    # A folder: build the dataset in a scratch store beside it, then move it into place.
    path = Path(path_or_id).expanduser().resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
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


# -- reading -------------------------------------------------------------------------------------
def open_dataset(path_or_id: str | os.PathLike, root: str | os.PathLike | None = None):
    """The ``minari.MinariDataset`` at a folder path (or its ``data/``) or of a dataset id."""

    if is_dataset_id(path_or_id):
        with _minari_root(root):
            return minari.load_dataset(str(path_or_id))
    path = Path(path_or_id).expanduser()
    data = path / "data" if (path / "data").is_dir() else path
    if not (data / "metadata.json").is_file():
        raise FileNotFoundError(f"no demonstration dataset at {path} (expected {path / 'data' / 'metadata.json'})")
    return minari.MinariDataset(str(data))


def load_demos(path_or_id: str | os.PathLike, root: str | os.PathLike | None = None) -> list:
    """All episodes of a dataset as Minari ``EpisodeData`` (arrays as in the module docstring)."""
    return list(open_dataset(path_or_id, root).iterate_episodes())


def episode_metadata(path_or_id: str | os.PathLike, root: str | os.PathLike | None = None) -> list[dict]:
    """The episode metadata of a dataset, in episode order: ``seed`` (the reset's), ``options`` (the reset
    options, when there were any), ``id``, ``total_steps`` (Minari's ``storage.get_episode_metadata``)."""
    dataset = open_dataset(path_or_id, root)
    return list(dataset.storage.get_episode_metadata(dataset.episode_indices))


def episode_seeds(path_or_id: str | os.PathLike, root: str | os.PathLike | None = None) -> list[int]:
    """The reset seed of every episode of a dataset, in episode order (a recording's ``Recording.seeds``)."""
    return [int(meta["seed"]) for meta in episode_metadata(path_or_id, root)]


def as_episodes(demos, root: str | os.PathLike | None = None) -> list:
    """``demos`` as a list of episodes: loaded when it is a dataset's path or id, else as given."""
    return load_demos(demos, root) if isinstance(demos, (str, os.PathLike)) else list(demos)


def fit_observations(episodes: list, space) -> list:
    """Episodes recorded with more observation than a model sees, cut to its Dict ``space``: only its keys, and a
    state ``observation`` vector cut to the proprioception when ``space`` has only that (an image-only
    ``obs_mode``). A camera policy's demonstrations are recorded with ``obs_mode="state+rgbd"``, since the
    scripted expert reads the state. Episodes that fit already are returned as they are.

    :raise ValueError: a key of ``space`` the episodes lack, or an ``observation`` that cannot be cut to it
    """
    import dataclasses

    from jenga_gym.envs.observation import cut_observation

    keys, size = list(space.spaces), space["observation"].shape[-1]
    out = []
    for ep in episodes:
        observations = cut_observation(ep.observations, keys, size)
        same = observations.keys() == ep.observations.keys() and observations["observation"].shape[-1] == \
            ep.observations["observation"].shape[-1]
        out.append(ep if same else dataclasses.replace(ep, observations=observations))
    return out


def to_transitions(demos, next_observations: bool = True) -> dict[str, Any]:
    """Episodes (or a dataset's path or id) flattened to ``N`` transitions.

    :param next_observations: whether to make ``next_observation`` too; behaviour cloning needs none, and a
        camera dataset's copy of it is as large as the images themselves
    :return: ``observation`` and (unless ``next_observations`` is false) ``next_observation`` (dicts of (N, d)
        arrays), ``action`` (N, A), ``reward``, ``terminated``, ``truncated`` (N,), ``info`` (dict of (N,)
        arrays: the info that came with the next observation), ``episode`` (N,) the episode's index in ``demos``
    """
    episodes = as_episodes(demos)
    if not episodes:
        raise ValueError("no episodes")

    def cat(parts):
        return np.concatenate(parts, axis=0)

    keys = list(episodes[0].observations)
    data = {"observation": {k: cat([ep.observations[k][:-1] for ep in episodes]) for k in keys}}
    if next_observations:
        data["next_observation"] = {k: cat([ep.observations[k][1:] for ep in episodes]) for k in keys}
    return {
        **data,
        "action": cat([ep.actions for ep in episodes]),
        "reward": cat([ep.rewards for ep in episodes]),
        "terminated": cat([ep.terminations for ep in episodes]),
        "truncated": cat([ep.truncations for ep in episodes]),
        "info": {k: cat([np.asarray(ep.infos[k])[1:] for ep in episodes]) for k in episodes[0].infos},
        "episode": cat([np.full(len(ep), i) for i, ep in enumerate(episodes)]),
    }
