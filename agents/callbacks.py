"""The Stable-Baselines3 callbacks of a training run: periodic success evaluation on fixed seeds
(the learning curve and the best model) and atomic checkpoints, into the run folder of
:mod:`agents.runs`."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

import jenga_gym  # noqa: F401  (registers the environment)
from agents.rollout import episode_options, run_episode
from agents.runs import model_file, read_evaluations, save_model, write_evaluations, write_progress

__all__ = ["EVAL_SEED_OFFSET", "SuccessEval", "Checkpoint"]

# The periodic evaluation's episode i runs seed EVAL_SEED_OFFSET + training seed + i, away from
# the seeds the closing comparison and the demonstrations start at.
EVAL_SEED_OFFSET = 10_000


class SuccessEval(BaseCallback):
    """Success rate of the policy on the same ``eval_episodes`` seeded episodes every ``eval_freq``
    steps (and at the start): appended to ``evaluations.npz``, logged as ``eval/success_rate``,
    and the model saved as ``best_model.zip`` when it is the best so far. A resumed run's curve
    goes on from the saved one.

    :param run: the run folder
    :param env_id: the environment to evaluate in (a copy of its own, made here)
    :param env_kwargs: its keyword arguments; also give the episodes' reset options
        (:func:`agents.evaluate.episode_options`)
    :param eval_freq: steps between evaluations (0: never periodically)
    :param eval_episodes: episodes per evaluation
    :param seed: the training seed
    """

    def __init__(self, run: Path, env_id: str, env_kwargs: dict, eval_freq: int, eval_episodes: int, seed: int):
        super().__init__()
        self.run, self.env_kwargs = run, env_kwargs
        self.eval_freq, self.eval_episodes, self.first_seed = eval_freq, eval_episodes, EVAL_SEED_OFFSET + seed
        self.env = gym.make(env_id, **env_kwargs)
        self.timesteps, self.success = read_evaluations(run)
        self.best = float(np.max(np.mean(self.success, axis=1))) if self.timesteps else -1.0
        self._last = self.timesteps[-1] if self.timesteps else 0

    def _on_training_start(self) -> None:
        if self.eval_freq > 0 and not self.timesteps:  # the starting point of the curve
            self.num_timesteps = self.model.num_timesteps
            self.evaluate()

    def _on_step(self) -> bool:
        if self.eval_freq > 0 and self.num_timesteps - self._last >= self.eval_freq:
            self._last = self.num_timesteps
            self.evaluate()
        return True

    def evaluate(self) -> float:
        """Run the evaluation episodes now; :return: their success rate"""
        results = [run_episode(self.model, self.env, self.first_seed + i,
                               episode_options(self.env, self.env_kwargs, i)) for i in range(self.eval_episodes)]
        rate = [float(r.success) for r in results]
        self.timesteps.append(int(self.num_timesteps))
        self.success.append(rate)
        mean = float(np.mean(rate))
        self.logger.record("eval/success_rate", mean)
        print(f"[eval] {self.num_timesteps} steps: success {mean:.0%} over {self.eval_episodes} episodes", flush=True)
        write_evaluations(self.run, self.timesteps, self.success)
        if mean >= self.best:  # ties go to the later, longer-trained model
            self.best = mean
            save_model(self.model, self.run / "best_model.zip", with_buffer=False)
        return mean

    def close(self) -> None:
        """Close the evaluation environment."""
        self.env.close()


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
