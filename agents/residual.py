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

from pathlib import Path

import gymnasium as gym
import numpy as np

from agents.inference import lean
from agents.io import atomic_write
from agents.scripted import ExpertSettings
from jenga_gym.envs.observation import obs_field
from jenga_gym.validation import is_finite_number

__all__ = ["GATES", "ResidualEnv", "ResidualPolicy", "combine", "residual_base", "save_residual",
           "zero_residual_actor"]


def _check_scale(scale: float) -> float:
    if not (is_finite_number(scale) and 0.0 < scale <= 2.0):
        raise ValueError(f"the residual's scale must be in (0, 2] (a fraction of the action range), got {scale!r}")
    return float(scale)


GATES = ("none", "speed", "transit", "speed_off_tower")
TRANSIT = 0.95  # the "transit" gate opens while the base drives a motion axis at this much of its limit, or more
OVER_TOWER = ExpertSettings.tower_radius  # m: an empty cup this close (x-y) to the slot is leaving the tower


def _check_gate(gate: str) -> str:
    if gate not in GATES:
        raise ValueError(f"the residual's gate must be one of {list(GATES)}, got {gate!r}")
    return gate


def _leaving_the_tower(observation) -> bool:
    """Whether the cup is empty and over the tower: just after a release, on the way off the top layer."""
    o = np.asarray(observation["observation"] if isinstance(observation, dict) else observation)
    held = obs_field(o, "suction_on_held")[1] > 0.5
    off = obs_field(o, "tool_position")[:2] - obs_field(o, "slot_position")[:2]
    return not held and float(np.hypot(*off)) < OVER_TOWER


def combine(base_action: np.ndarray, residual: np.ndarray, scale: float, gate: str = "none",
            observation=None) -> np.ndarray:
    """The executed action: the base's motion plus ``scale`` times the residual, clipped to [-1, 1];
    the base's suction command (the last entry) unchanged.

    ``gate`` decides where the residual may act: ``"none"`` everywhere; ``"speed"``: its bound shrinks with
    the base's own speed (its largest motion entry), so where the base moves slowly (the last centimetres
    to a block or a slot) the residual can change little; ``"transit"``: only while the base drives some
    motion axis at its limit (``TRANSIT``), i.e. on the way between the feeder and the tower, and never in
    the fine work at either end; ``"speed_off_tower"``: as ``"speed"``, and closed while the cup is empty
    over the tower (``OVER_TOWER``), the states after a release that a policy trained on single blocks never
    meets; it reads ``observation`` (one observation of the env's, a dict or its vector)."""
    action = np.array(base_action, dtype=np.float32, copy=True)
    speed = float(np.max(np.abs(action[:-1])))
    if gate == "speed_off_tower":
        if observation is None:
            raise ValueError("the 'speed_off_tower' gate reads the observation: pass observation=")
        if _leaving_the_tower(observation):
            return action
    if gate in ("speed", "speed_off_tower"):
        scale = scale * speed
    elif gate == "transit" and speed < TRANSIT:
        return action
    motion = action[:-1] + scale * np.asarray(residual, dtype=np.float32)
    action[:-1] = np.clip(motion, -1.0, 1.0)
    return action


class ResidualEnv(gym.Wrapper):
    """The environment as the residual sees it: its action is the correction to ``base``'s motion.

    The observation, termination and ``info`` are the wrapped environment's; ``info`` also holds the
    step's ``base_action`` and the executed ``action``. The reward is the wrapped environment's, less
    ``cost`` times the squared change the residual made to the base's motion (summed over the axes, in
    action units), so a residual departs from the base only where that pays.

    :param env: a ``JengaTower-v0`` environment (either action mode)
    :param base: the frozen base policy (anything with SB3's ``predict``); a model gets the lean path
    :param scale: the residual's bound, a fraction of the action range, in (0, 2]
    :param gate: where the residual acts, one of :data:`GATES` (:func:`combine`)
    :param cost: reward lost per unit of squared change to the base's motion, >= 0
    """

    def __init__(self, env: gym.Env, base, scale: float = 0.5, gate: str = "none", cost: float = 0.0):
        super().__init__(env)
        if not (is_finite_number(cost) and cost >= 0.0):
            raise ValueError(f"the residual's cost must be a number >= 0, got {cost!r}")
        self.base = lean(base)
        self.scale = _check_scale(scale)
        self.gate = _check_gate(gate)
        self.cost = float(cost)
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
        action = combine(base_action, np.clip(residual, -1.0, 1.0), self.scale, self.gate, self._obs)
        self._obs, reward, terminated, truncated, info = self.env.step(action)
        info = {**info, "base_action": base_action, "action": action}
        if self.cost:
            reward = float(reward) - self.cost * float(np.sum((action[:-1] - base_action[:-1]) ** 2))
        return self._obs, reward, terminated, truncated, info


class ResidualPolicy:
    """The base plus the learned residual, behind SB3's ``predict`` (deterministic: both act by their mode).

    :param base: the frozen base policy
    :param residual: the trained residual (an SB3 model of :class:`ResidualEnv`'s spaces)
    :param scale: the scale it was trained with
    :param gate: the gate it was trained with
    """

    def __init__(self, base, residual, scale: float, gate: str = "none"):
        self.base, self.residual, self.scale = lean(base), lean(residual), _check_scale(scale)
        self.gate = _check_gate(gate)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        base_action, _ = self.base.predict(observation, deterministic=True)
        correction, _ = self.residual.predict(observation, deterministic=deterministic)
        return combine(base_action, correction, self.scale, self.gate, observation), state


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


def save_residual(model, path: str | Path, base: str | Path, scale: float, gate: str = "none") -> Path:
    """Save a trained residual so that :func:`agents.policies.load_policy` (and so ``jenga-evaluate``) loads
    it as the combined policy: the model's file carries its base's path (relative to the residual's own
    folder when the base lies there or below), its scale and its gate. Written atomically.

    :return: the written path
    """
    path = Path(path).with_suffix(".zip")
    base = Path(base).resolve()
    try:
        base_ref = str(base.relative_to(path.parent.resolve()))
    except ValueError:
        base_ref = str(base)
    model.residual_settings = {"base": base_ref, "scale": _check_scale(scale), "gate": _check_gate(gate)}
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, model.save)
    return path


def residual_base(model, path: str | Path) -> Path:
    """Where the base of a residual ``model`` loaded from ``path`` (saved by :func:`save_residual`) lies."""
    base = Path(model.residual_settings["base"])
    return base if base.is_absolute() else Path(path).parent / base
