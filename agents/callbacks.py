"""The Stable-Baselines3 callbacks of a training run: periodic success evaluation on fixed seeds
(the learning curve and the best model) and atomic checkpoints, into the run folder of
:mod:`agents.runs`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

import jenga_gym  # noqa: F401  (registers the environment)
from agents.cli import check_int_setting, settings_from_yaml
from agents.rollout import episode_options, run_episode
from agents.runs import (
    BEST_MODEL,
    model_file,
    read_block_outcomes,
    read_episode_steps,
    read_evaluations,
    save_model,
    write_evaluations,
    write_progress,
)

__all__ = ["EVAL_SEED_OFFSET", "ChainEval", "SuccessEval", "Checkpoint"]

# The periodic evaluation's episode i runs seed EVAL_SEED_OFFSET + training seed + i, away from
# the seeds the closing comparison and the demonstrations start at.
EVAL_SEED_OFFSET = 10_000
CHAIN_SEED_OFFSET = 1_000  # chained episodes: EVAL_SEED_OFFSET + seed + 1 000 + i
TOWER_SEED_OFFSET = 2_000  # the k-th whole build of a run: EVAL_SEED_OFFSET + seed + 2 000 + k


@dataclass(frozen=True)
class ChainEval:
    """Chained episodes in the periodic evaluation, so that the best model is chosen on chaining.

    :param episodes: chained episodes per evaluation (0: none)
    :param env_kwargs: their environment arguments over the training's (default: a whole layer,
        3 blocks, from layers spread as :func:`agents.rollout.episode_options` spreads them)
    :param tower_every: also whole 54-block builds every this many evaluations (0: never)
    :param towers: whole builds in each of those evaluations
    """

    episodes: int = 0
    env_kwargs: dict = field(default_factory=lambda: {"blocks_per_episode": 3})
    tower_every: int = 0
    towers: int = 1

    def __post_init__(self) -> None:
        check_int_setting("chain_eval", "towers", self.towers, 1, 1_000)
        for name in ("episodes", "tower_every"):
            check_int_setting("chain_eval", name, getattr(self, name), 0, 10_000)
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"chain_eval.env_kwargs must be a mapping, got {self.env_kwargs!r}")

    @classmethod
    def from_yaml(cls, entry: dict | None) -> ChainEval:
        """From the YAML's ``chain_eval: {episodes, env_kwargs, tower_every, towers}`` (absent: no chained
        evaluation)."""
        return settings_from_yaml(cls, entry, "chain_eval")


# The tracks of the periodic evaluation: single blocks as trained, chained episodes, whole builds.
TOWER_KWARGS = {"blocks_per_episode": 54, "start_layers": 0, "start_held": 0.0}


class SuccessEval(BaseCallback):
    """Success of the policy on the same seeded episodes every ``eval_freq`` steps (and at the
    start), appended to the run's evaluation files (:func:`agents.runs.evaluations_file`) and
    logged (``eval/success_rate``, ``eval/chain_block_rate``, ``eval/tower_success``); the model
    is saved as ``best_model.zip`` when its selection score is the best so far: the chained
    episodes' share of blocks placed when ``chain`` has episodes, else the single-block success
    (with no single-block episodes, the whole builds' share of blocks placed, else 0).
    A resumed run's curves go on from the saved ones.

    :param run: the run folder
    :param env_id: the environment to evaluate in (copies of its own, made here)
    :param env_kwargs: the training's keyword arguments; also give the episodes' reset options
        (:func:`agents.rollout.episode_options`)
    :param eval_freq: steps between evaluations (0: never periodically)
    :param eval_episodes: single-block episodes per evaluation
    :param seed: the training seed
    :param chain: the chained episodes and whole builds to add (default none)
    :param acting: the policy that acts for the model in the episodes (default the model itself; a residual's
        is the residual on its base, :class:`agents.residual.ResidualPolicy`)
    """

    def __init__(self, run: Path, env_id: str, env_kwargs: dict, eval_freq: int, eval_episodes: int, seed: int,
                 chain: ChainEval | None = None, acting: Callable | None = None):
        super().__init__()
        self.acting = acting or (lambda model: model)
        self.run, self.env_kwargs, self.chain = run, env_kwargs, chain or ChainEval()
        self.eval_freq, self.eval_episodes, self.first_seed = eval_freq, eval_episodes, EVAL_SEED_OFFSET + seed
        self.env = gym.make(env_id, **env_kwargs)
        self.chain_kwargs = {**env_kwargs, **self.chain.env_kwargs}
        self.chain_env = gym.make(env_id, **self.chain_kwargs) if self.chain.episodes else None
        self.tower_env = gym.make(env_id, **{**env_kwargs, **TOWER_KWARGS}) if self.chain.tower_every else None
        self.timesteps, self.success = read_evaluations(run)
        self.tracks = {track: (*read_evaluations(run, track), read_block_outcomes(run, track),
                               read_episode_steps(run, track))
                       for track in ("chain", "tower")}
        scores = self._scores()
        self.best = max(scores) if scores else -1.0
        self._last = self.timesteps[-1] if self.timesteps else 0

    def _scores(self) -> list[float]:
        """The selection score of every evaluation so far."""
        if self.chain.episodes:
            return [float(np.mean(blocks)) for blocks in self.tracks["chain"][2]]
        return [float(np.mean(rate)) for rate in self.success]

    def _on_training_start(self) -> None:
        if self.eval_freq > 0 and not self.timesteps:  # the starting point of the curve
            self.num_timesteps = self.model.num_timesteps
            self.evaluate()

    def _on_step(self) -> bool:
        if self.eval_freq > 0 and self.num_timesteps - self._last >= self.eval_freq:
            self._last = self.num_timesteps
            self.evaluate()
        return True

    def _episodes(self, env: gym.Env, env_kwargs: dict, first_seed: int, n: int) -> list:
        policy = self.acting(self.model)
        return [run_episode(policy, env, first_seed + i, episode_options(env, env_kwargs, i)) for i in range(n)]

    def _record(self, track: str, results: list) -> float:
        """Append a chained track's results; :return: its share of blocks placed"""
        steps, successes, blocks, episode_steps = self.tracks[track]
        steps.append(int(self.num_timesteps))
        successes.append([float(r.success) for r in results])
        # Older runs have no steps for their earlier evaluations: they stay unrecorded rather than misaligned.
        recorded = len(episode_steps) == len(steps) - 1
        if recorded:
            episode_steps.append([int(r.steps) for r in results])
        # Episode by episode, each its placed blocks then the ones it did not place: a build's count survives.
        blocks.append([outcome for r in results
                       for outcome in [1.0] * r.blocks_placed + [0.0] * (r.blocks_to_place - r.blocks_placed)])
        write_evaluations(self.run, steps, successes, track, blocks, episode_steps if recorded else None)
        return float(np.mean(blocks[-1]))

    def evaluate(self) -> float:
        """Run the evaluation episodes now; :return: the selection score (see the class)"""
        results = self._episodes(self.env, self.env_kwargs, self.first_seed, self.eval_episodes)
        rate = [float(r.success) for r in results]
        self.timesteps.append(int(self.num_timesteps))
        self.success.append(rate)
        line = f"[eval] {self.num_timesteps} steps: "
        score = None  # eval_episodes 0: the score comes from the chained episodes or the whole builds, if any
        if rate:
            score = float(np.mean(rate))
            self.logger.record("eval/success_rate", score)
            line += f"success {score:.0%} over {self.eval_episodes} episodes"
        else:
            line += "no single-block episodes"
        write_evaluations(self.run, self.timesteps, self.success)
        if self.chain_env is not None:
            chained = self._episodes(self.chain_env, self.chain_kwargs, self.first_seed + CHAIN_SEED_OFFSET,
                                     self.chain.episodes)
            score = self._record("chain", chained)
            self.logger.record("eval/chain_block_rate", score)
            line += f"; chained: {score:.0%} of blocks placed over {self.chain.episodes} episodes"
        if self.tower_env is not None and (len(self.timesteps) - 1) % self.chain.tower_every == 0:
            k = len(self.tracks["tower"][0]) * self.chain.towers  # builds so far: every build has its own seed
            builds = self._episodes(self.tower_env, TOWER_KWARGS, self.first_seed + TOWER_SEED_OFFSET + k,
                                    self.chain.towers)
            placed = self._record("tower", builds)
            score = placed if score is None else score
            towers = float(np.mean([b.success for b in builds]))
            self.logger.record("eval/tower_success", towers)
            line += (f"; whole builds: {sum(b.success for b in builds)}/{len(builds)} complete, {placed:.0%} of "
                     f"blocks placed")
        print(line, flush=True)
        score = 0.0 if score is None else score
        if score >= self.best:  # ties go to the later, longer-trained model
            self.best = score
            save_model(self.model, self.run / BEST_MODEL, with_buffer=False)
        return score

    def evaluate_at(self, model) -> float:
        """Evaluate ``model`` now, at its step count, outside SB3's ``learn`` (a clone-only run's evaluation, a
        DAgger round's). :return: the selection score"""
        self.init_callback(model)
        self.num_timesteps = self._last = model.num_timesteps
        return self.evaluate()

    def close(self) -> None:
        """Close the evaluation environments."""
        for env in (self.env, self.chain_env, self.tower_env):
            if env is not None:
                env.close()


class Checkpoint(BaseCallback):
    """The model and replay buffer saved as ``<env_id>.zip`` every ``save_freq`` steps, with
    ``progress.yml``.

    :param run: the run folder
    :param env_id: names the model file
    :param save_freq: steps between checkpoints (0: never)
    """

    def __init__(self, run: Path, env_id: str, save_freq: int):
        super().__init__()
        self.run, self.env_id, self.save_freq = run, env_id, save_freq
        self._last = 0

    def _on_training_start(self) -> None:
        self._last = self.num_timesteps

    def _on_step(self) -> bool:
        if self.save_freq > 0 and self.num_timesteps - self._last >= self.save_freq:
            self._last = self.num_timesteps
            save_model(self.model, model_file(self.run, self.env_id))
            write_progress(self.run, self.model.num_timesteps)
        return True
