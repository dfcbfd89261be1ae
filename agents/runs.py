"""The folder of a training run: its name, its files, and how each is written (atomically).

``<log_folder>/<algo>/<env>_<n>/`` (rl-baselines3-zoo's layout) holds

======================================  =========================================================
``config.yml``                          what the run is (written once; ``--resume`` reads it)
``<env>.zip``                           the model, saved at the end and at every checkpoint
``<env>_replay_buffer.pkl``             its replay buffer (off-policy algorithms)
``best_model.zip``                      the best model of the periodic evaluation (ties: the later)
``evaluations.npz``                     ``timesteps`` (n,) and ``successes`` (n, episodes) of it
``progress.yml``                        ``num_timesteps`` of the last save
``timing.yml``                          wall time and rate of the last session
``demos_timing.yml``                    wall time of recording, replay-buffer seeding and cloning
``learning_curve.png``                  the periodic evaluation as a curve
``comparison/``                         the closing comparison with the scripted expert
``dagger/``                             DAgger rounds: ``round_<r>/`` datasets, ``learner_<r>.zip``
                                        policies that made them, ``progress.yml`` the rounds done
``tb/``                                 TensorBoard logs
======================================  =========================================================

A reader never sees a half-written file (:func:`agents.io.atomic_write`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.io import atomic_write

__all__ = ["CONFIG", "EVALUATIONS", "PROGRESS", "TIMING", "DEMOS_TIMING", "BEST_MODEL", "LEARNING_CURVE", "COMPARISON",
           "TENSORBOARD", "SWEEP_TIMING", "run_folder", "read_yaml", "steps_done", "next_run_folder", "model_file",
           "save_model", "write_yaml", "write_progress", "evaluations_file", "read_evaluations", "read_block_outcomes",
           "write_evaluations", "portable_command"]

# The names in a run folder (the module docstring's table).
CONFIG = "config.yml"
EVALUATIONS = "evaluations.npz"
PROGRESS = "progress.yml"
TIMING = "timing.yml"
DEMOS_TIMING = "demos_timing.yml"
BEST_MODEL = "best_model.zip"
LEARNING_CURVE = "learning_curve.png"
COMPARISON = "comparison"
TENSORBOARD = "tb"
DAGGER = "dagger"  # its own progress.yml (PROGRESS) lists the rounds done
SWEEP_TIMING = "sweep_timing.yml"  # the wall time of every session agents.sweep ran


def portable_command(argv: Sequence[str], root: str | Path | None = None) -> str:
    """``argv`` as one line for a run's records, each absolute path inside ``root`` (default: the working
    directory, normally the repository) written relative to it: a committed record names no folder of the
    machine that made it. Paths outside ``root`` stay as they are."""
    base = Path(root or os.getcwd()).resolve()

    def portable(token: str) -> str:
        path = Path(token)
        if not path.is_absolute():
            return token
        try:
            return Path(os.path.normpath(path)).relative_to(base).as_posix()  # not resolved: a venv's python is a link
        except ValueError:
            return token

    return " ".join(portable(str(token)) for token in argv)


def run_folder(log_folder: str | Path, algo: str, env_id: str, run_id: int) -> Path:
    """``<log_folder>/<algo>/<env_id>_<run_id>`` (not made)."""
    return Path(log_folder) / algo / f"{env_id}_{run_id}"


def next_run_folder(log_folder: str | Path, algo: str, env_id: str, run_id: int | None = None) -> Path:
    """``<log_folder>/<algo>/<env_id>_<n>``, made, with n one more than the last run's, or ``run_id``
    (as rl-zoo's experiment id; a sweep gives each seed its own). A folder of that id that already
    holds a run's ``config.yml`` is refused: continue it with ``--resume`` instead.
    """
    base = Path(log_folder) / algo
    base.mkdir(parents=True, exist_ok=True)
    if run_id is not None:
        folder = run_folder(log_folder, algo, env_id, run_id)
        if (folder / CONFIG).exists():
            raise FileExistsError(f"run {str(folder)!r} exists already: continue it with --resume {folder}")
        folder.mkdir(exist_ok=True)
        return folder
    taken = [int(p.name.rsplit("_", 1)[1]) for p in base.glob(f"{env_id}_*") if p.name.rsplit("_", 1)[1].isdigit()]
    folder = base / f"{env_id}_{max(taken, default=0) + 1}"
    folder.mkdir()
    return folder


def model_file(run: Path, env_id: str) -> Path:
    """The run's model, ``<env_id>.zip``."""
    return run / f"{env_id}.zip"


def replay_buffer_file(model_path: Path) -> Path:
    """The replay buffer saved beside ``model_path``."""
    return model_path.with_name(model_path.stem + "_replay_buffer.pkl")


def save_model(model, path: Path, with_buffer: bool = True) -> None:
    """The model (``path``, a .zip) and, for off-policy algorithms, its replay buffer beside it."""
    atomic_write(path, lambda tmp: model.save(tmp))
    if with_buffer and getattr(model, "replay_buffer", None) is not None:
        atomic_write(replay_buffer_file(path), lambda tmp: model.save_replay_buffer(tmp))


def read_yaml(path: Path) -> dict:
    """A run file's YAML mapping; an empty one when the file is missing or unreadable (a run still starting)."""
    try:
        return yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError):
        return {}


def steps_done(run: Path) -> int:
    """Steps of the run's last saved model (``progress.yml``, else ``timing.yml``), 0 if none."""
    for name in (PROGRESS, TIMING):
        steps = read_yaml(run / name).get("num_timesteps")
        if steps is not None:
            return int(steps)
    return 0


def write_yaml(path: Path, data: dict[str, Any], sort_keys: bool = True) -> None:
    """``data`` as a YAML file."""
    atomic_write(path, lambda tmp: tmp.write_text(yaml.safe_dump(data, sort_keys=sort_keys)))


def write_progress(run: Path, timesteps: int) -> None:
    """``progress.yml``: the step count the saved model has reached."""
    write_yaml(run / PROGRESS, {"num_timesteps": int(timesteps)})


def evaluations_file(run: Path, track: str = "single") -> Path:
    """The periodic evaluation's file of a track: ``evaluations.npz`` for single blocks (rl-zoo's
    name), ``evaluations_<track>.npz`` for the chained ones (``chain``, ``tower``)."""
    return run / (EVALUATIONS if track == "single" else f"evaluations_{track}.npz")


def read_evaluations(run: Path, track: str = "single") -> tuple[list[int], list[list[float]]]:
    """(timesteps, success of each episode) of a track's periodic evaluation so far; empty without its file."""
    path = evaluations_file(run, track)
    if not path.exists():
        return [], []
    with np.load(path) as data:
        return data["timesteps"].tolist(), data["successes"].tolist()


def read_block_outcomes(run: Path, track: str) -> list[list[float]]:
    """Whether each attempted block of a chained track's evaluations was placed (1) or not (0): per evaluation,
    episode after episode, each episode's placed blocks first (runs before 2026-12-18 wrote all the placed
    blocks of an evaluation first, so only the evaluation's total is theirs)."""
    path = evaluations_file(run, track)
    if not path.exists():
        return []
    with np.load(path) as data:
        return data["blocks"].tolist() if "blocks" in data else data["successes"].tolist()


def read_episode_steps(run: Path, track: str) -> list[list[int]]:
    """The control steps of each episode of a chained track's evaluations (empty: not recorded, as in runs
    before 2026-12-18)."""
    path = evaluations_file(run, track)
    if not path.exists():
        return []
    with np.load(path) as data:
        return data["episode_steps"].tolist() if "episode_steps" in data else []


def write_evaluations(run: Path, timesteps: list[int], successes: list[list[float]], track: str = "single",
                      blocks: list[list[float]] | None = None, episode_steps: list[list[int]] | None = None) -> None:
    """A track's evaluation file: ``timesteps`` (n,), ``successes`` (n, episodes) and, for chained
    episodes, ``blocks`` (n, blocks attempted): 1 for each block placed, and ``episode_steps`` (n, episodes):
    the control steps each episode took."""
    arrays = {"timesteps": np.array(timesteps), "successes": np.array(successes)}
    if blocks is not None:
        arrays["blocks"] = np.array(blocks)
    if episode_steps is not None:
        arrays["episode_steps"] = np.array(episode_steps, dtype=np.int64)

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as f:  # closed before the rename
            np.savez(f, **arrays)

    atomic_write(evaluations_file(run, track), write)
