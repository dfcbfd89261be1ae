"""A residual policy on a frozen base: online RL that cannot unlearn the clone it starts from.

The base (a behaviour clone, or the scripted expert) acts; the learned policy adds a bounded correction
to the base's motion, and never touches the suction command:

    action[:-1] = clip(base(obs)[:-1] + scale * residual(obs), -1, 1)
    action[-1]  = base(obs)[-1]

With the residual at zero the agent *is* the base, so an online run starts exactly at the clone's figures
and the base cannot be washed out by a critic that knows nothing yet (the residual-policy recipe of
Policy Decorator 2024 and ResiP 2024). ``scale`` bounds how far the learner can move away from the base
in one step: at 0.5, half of the action range of each motion axis (7.5 mm of tool motion per step in
cartesian mode).

:class:`ResidualEnv` is the environment the residual is trained in (a Gymnasium wrapper whose action
space is the residual's); :class:`ResidualPolicy` is the combined policy, for evaluation and rollouts;
:func:`zero_residual_actor` starts a SAC actor at residual zero with a chosen exploration width.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from agents.inference import lean
from jenga_gym.validation import is_finite_number

__all__ = ["ResidualEnv", "ResidualPolicy", "combine", "zero_residual_actor"]


def _check_scale(scale: float) -> float:
    if not (is_finite_number(scale) and 0.0 < scale <= 2.0):
        raise ValueError(f"the residual's scale must be in (0, 2] (a fraction of the action range), got {scale!r}")
    return float(scale)


def combine(base_action: np.ndarray, residual: np.ndarray, scale: float, gated: bool = False) -> np.ndarray:
    """The executed action: the base's motion plus ``scale`` times the residual, clipped to [-1, 1];
    the base's suction command (the last entry) unchanged. ``gated``: the residual's bound also shrinks
    with the base's own speed (its largest motion entry), so where the base moves slowly (the last
    centimetres to a block or a slot) the residual can change little."""
    action = np.array(base_action, dtype=np.float32, copy=True)
    if gated:
        scale = scale * float(np.max(np.abs(action[:-1])))
    motion = action[:-1] + scale * np.asarray(residual, dtype=np.float32)
    action[:-1] = np.clip(motion, -1.0, 1.0)
    return action


class ResidualEnv(gym.Wrapper):
    """The environment as the residual sees it: its action is the correction to ``base``'s motion.

    The observation, reward, termination and ``info`` are the wrapped environment's; ``info`` also holds
    the step's ``base_action`` and the executed ``action``.

    :param env: a ``JengaTower-v0`` environment (either action mode)
    :param base: the frozen base policy (anything with SB3's ``predict``); a model gets the lean path
    :param scale: the residual's bound, a fraction of the action range, in (0, 2]
    :param gated: the bound shrinks with the base's speed (:func:`combine`)
    """

    def __init__(self, env: gym.Env, base, scale: float = 0.5, gated: bool = False):
        super().__init__(env)
        self.base = lean(base)
        self.scale = _check_scale(scale)
        self.gated = bool(gated)
        n_motion = env.action_space.shape[0] - 1
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(n_motion,), dtype=np.float32)
        self._obs = None

    def reset(self, **kwargs):
        self._obs, info = self.env.reset(**kwargs)
        return self._obs, info

    def step(self, residual):
        residual = np.asarray(residual, dtype=np.float32)
        if residual.shape != self.action_space.shape or not np.all(np.isfinite(residual)):
            raise ValueError(f"the residual must be {self.action_space.shape[0]} finite numbers in [-1, 1], "
                             f"got {residual!r}")
        base_action, _ = self.base.predict(self._obs, deterministic=True)
        action = combine(base_action, np.clip(residual, -1.0, 1.0), self.scale, self.gated)
        self._obs, reward, terminated, truncated, info = self.env.step(action)
        info = {**info, "base_action": base_action, "action": action}
        return self._obs, reward, terminated, truncated, info


class ResidualPolicy:
    """The base plus the learned residual, behind SB3's ``predict`` (deterministic: both act by their mode).

    :param base: the frozen base policy
    :param residual: the trained residual (an SB3 model of :class:`ResidualEnv`'s spaces)
    :param scale: the scale it was trained with
    :param gated: whether it was trained gated
    """

    def __init__(self, base, residual, scale: float, gated: bool = False):
        self.base, self.residual, self.scale = lean(base), lean(residual), _check_scale(scale)
        self.gated = bool(gated)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        base_action, _ = self.base.predict(observation, deterministic=True)
        correction, _ = self.residual.predict(observation, deterministic=deterministic)
        return combine(base_action, correction, self.scale, self.gated), state


def zero_residual_actor(model, log_std: float = -1.0) -> None:
    """Start a SAC (or TQC) actor at residual zero: its mean layer's weights and bias zeroed, its
    log-std layer's weights zeroed and its bias ``log_std``, so every first action is the base's plus
    Gaussian noise of ``exp(log_std)`` (before the tanh) on each residual axis."""
    import torch

    actor = model.actor
    with torch.no_grad():
        actor.mu.weight.zero_()
        actor.mu.bias.zero_()
        actor.log_std.weight.zero_()
        actor.log_std.bias.fill_(float(log_std))
