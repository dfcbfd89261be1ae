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

from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np

from agents.block_episodes import BlockEpisodes
from agents.cli import check_int_setting, settings_from_yaml
from agents.inference import lean
from agents.io import atomic_write
from agents.scripted import ExpertSettings
from agents.shaping import FailurePenalty
from jenga_gym.envs.observation import obs_field
from jenga_gym.tower import BlockSpec
from jenga_gym.validation import is_finite_number

__all__ = ["GATES", "TURNS", "ResidualEnv", "ResidualPolicy", "ResidualSettings", "combine", "residual_base",
           "residual_env", "save_residual", "zero_residual_actor"]


def _check_scale(scale: float) -> float:
    if not (is_finite_number(scale) and 0.0 < scale <= 2.0):
        raise ValueError(f"the residual's scale must be in (0, 2] (a fraction of the action range), got {scale!r}")
    return float(scale)


GATES = ("none", "speed", "transit", "speed_off_tower", "speed_off_tower_moving", "speed_away_from_tower",
         "speed_clear_of_tower", "speed_above_tower")
TRANSIT = 0.95  # the "transit" gate opens while the base drives a motion axis at this much of its limit, or more
OVER_TOWER = ExpertSettings.tower_radius  # m: an empty cup this close (x-y) to the slot is leaving the tower
# m above the slot's centre: a cup this high is clear of the tower's top, the expert's own test
# (ExpertSettings: the carry height, the held block's bottom carry_clearance over the layer, less tower_clear_margin)
CLEAR_OF_TOWER = 1.5 * BlockSpec().height + ExpertSettings.carry_clearance - ExpertSettings.tower_clear_margin
AT_REST = 1e-3  # rad/s and rad: joints slower than this and this close to their goal are at rest


def _check_flag(value: bool, name: str) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be true or false, got {value!r}")
    return value


TURNS = (True, False, "holding")  # the residual may turn the tool: always, never, only with a block in the cup


def _check_turn(value: bool | str, name: str) -> bool | str:
    if not (isinstance(value, bool) or value == "holding"):
        raise ValueError(f"{name} must be true, false or 'holding', got {value!r}")
    return value


def _check_gate(gate: str) -> str:
    if gate not in GATES:
        raise ValueError(f"the residual's gate must be one of {list(GATES)}, got {gate!r}")
    return gate


def _vector(observation) -> np.ndarray:
    """The observation vector of one of the env's observations (a dict, or the vector itself)."""
    return np.asarray(observation["observation"] if isinstance(observation, dict) else observation)


def _over_the_tower(observation) -> bool:
    """Whether the cup is over the tower (within :data:`OVER_TOWER` of the slot, x-y)."""
    o = _vector(observation)
    off = obs_field(o, "tool_position")[:2] - obs_field(o, "slot_position")[:2]
    return float(np.hypot(*off)) < OVER_TOWER


def _below_the_tower_top(observation) -> bool:
    """Whether the cup is over the tower and lower than :data:`CLEAR_OF_TOWER` above the slot: setting a
    block down, letting go, or rising off the top layer."""
    o = _vector(observation)
    low = obs_field(o, "tool_position")[2] - obs_field(o, "slot_position")[2] < CLEAR_OF_TOWER
    return low and _over_the_tower(o)


def _holding(observation) -> bool:
    """Whether the cup holds a block."""
    o = _vector(observation)
    return obs_field(o, "suction_on_held")[1] > 0.5


def _leaving_the_tower(observation) -> bool:
    """Whether the cup is empty and over the tower: just after a release, on the way off the top layer."""
    return not _holding(observation) and _over_the_tower(observation)


def _at_rest(observation) -> bool:
    """Whether the arm stands still at its joint goal: at the start, or where the commanded motion is one
    the arm cannot make (an unreachable target leaves the goal where it was)."""
    o = _vector(observation)
    still = float(np.max(np.abs(obs_field(o, "joint_velocities")))) < AT_REST
    return still and float(np.max(np.abs(obs_field(o, "joint_goal") - obs_field(o, "joint_angles")))) < AT_REST


# The gates that read the observation, and where each is closed.
_CLOSED_WHERE = {
    "speed_off_tower": _leaving_the_tower,
    "speed_off_tower_moving": lambda observation: _leaving_the_tower(observation) or _at_rest(observation),
    "speed_away_from_tower": _over_the_tower,
    "speed_clear_of_tower": lambda observation: _over_the_tower(observation) and (
        _holding(observation) or _below_the_tower_top(observation)),
    "speed_above_tower": _below_the_tower_top,
}


def combine(base_action: np.ndarray, residual: np.ndarray, scale: float, gate: str = "none",
            observation=None, turn: bool | str = True) -> np.ndarray:
    """The executed action: the base's motion plus ``scale`` times the residual, clipped to [-1, 1];
    the base's suction command (the last entry) unchanged. With ``turn`` false the residual's last motion
    entry (the tool's turn: the heading in cartesian mode, q5 in joint mode) is dropped, so the base alone
    decides how the cup is turned on a block, and so whether the grasp heading suits the slot. With ``turn``
    ``"holding"`` it is dropped only while the cup is empty: the cup meets each block at the base's heading,
    and the residual may turn the block it carries (``observation`` is then needed).

    ``gate`` decides where the residual may act: ``"none"`` everywhere; ``"speed"``: its bound shrinks with
    the base's own speed (its largest motion entry), so where the base moves slowly (the last centimetres
    to a block or a slot) the residual can change little; ``"transit"``: only while the base drives some
    motion axis at its limit (``TRANSIT``), i.e. on the way between the feeder and the tower, and never in
    the fine work at either end; ``"speed_off_tower"``: as ``"speed"``, and closed while the cup is empty
    over the tower (``OVER_TOWER``), the states after a release that a policy trained on single blocks never
    meets; ``"speed_off_tower_moving"``: as ``"speed_off_tower"``, and closed while the arm is at rest
    (:data:`AT_REST`), so that a residual cannot hold the arm in place by adding up to a motion it cannot
    make (near the top of the reach the cartesian controller then keeps its goal, and a deterministic
    policy sees the same observation for ever); ``"speed_away_from_tower"``: as ``"speed"``, and closed
    whenever the cup is over the tower, carrying a block or not, so every placement and every departure from
    the tower is the base's alone; ``"speed_clear_of_tower"``: as ``"speed_away_from_tower"``, but open to an
    empty cup risen clear of the tower's top (:data:`CLEAR_OF_TOWER`), so the way from the tower to the
    next block is the residual's too; ``"speed_above_tower"``: as ``"speed"``, and closed while the cup is
    over the tower and below its clearance, carrying a block or not, so the carry over the slot is the
    residual's too, and every descent, release and rise off the top is the base's. The last five read
    ``observation`` (one observation of the env's, a dict or its vector)."""
    action = np.array(base_action, dtype=np.float32, copy=True)
    speed = float(np.max(np.abs(action[:-1])))
    closed = _CLOSED_WHERE.get(gate)
    if observation is None and (closed is not None or turn == "holding"):
        what = f"the {gate!r} gate" if closed is not None else "turn 'holding'"
        raise ValueError(f"{what} reads the observation: pass observation=")
    if closed is not None:
        if closed(observation):
            return action
    if gate == "transit":
        if speed < TRANSIT:
            return action
    elif gate != "none":  # every gate but these two bounds the residual by the base's own speed
        scale = scale * speed
    residual = np.array(residual, dtype=np.float32)
    if turn is False or (turn == "holding" and not _holding(observation)):
        residual[-1] = 0.0
    motion = action[:-1] + scale * residual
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
    :param turn: whether the residual may turn the tool, one of :data:`TURNS` (:func:`combine`); where it
        may not, its last entry is ignored
    """

    def __init__(self, env: gym.Env, base, scale: float = 0.5, gate: str = "none", cost: float = 0.0,
                 turn: bool | str = True):
        super().__init__(env)
        if not (is_finite_number(cost) and cost >= 0.0):
            raise ValueError(f"the residual's cost must be a number >= 0, got {cost!r}")
        self.base = lean(base)
        self.scale = _check_scale(scale)
        self.gate = _check_gate(gate)
        self.cost = float(cost)
        self.turn = _check_turn(turn, "the residual's turn")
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
        action = combine(base_action, np.clip(residual, -1.0, 1.0), self.scale, self.gate, self._obs, self.turn)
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
    :param turn: whether the residual turns the tool, one of :data:`TURNS` (as trained)
    """

    def __init__(self, base, residual, scale: float, gate: str = "none", turn: bool | str = True):
        self.base, self.residual, self.scale = lean(base), lean(residual), _check_scale(scale)
        self.gate, self.turn = _check_gate(gate), _check_turn(turn, "the residual's turn")

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        base_action, _ = self.base.predict(observation, deterministic=True)
        correction, _ = self.residual.predict(observation, deterministic=deterministic)
        return combine(base_action, correction, self.scale, self.gate, observation, self.turn), state


def zero_residual_actor(model, log_std: float = -1.0) -> None:
    """Start an actor at residual zero, so every first action is the base's plus Gaussian noise of
    ``exp(log_std)`` on each residual axis: a SAC (or TQC) actor's mean layer zeroed and its log-std layer's
    weights zeroed and bias ``log_std`` (the noise before the tanh); a PPO policy's action layer zeroed and its
    state-independent log-std ``log_std``."""
    import torch

    with torch.no_grad():
        if hasattr(model, "actor"):
            actor = model.actor
            actor.mu.weight.zero_()
            actor.mu.bias.zero_()
            actor.log_std.weight.zero_()
            actor.log_std.bias.fill_(float(log_std))
        else:
            model.policy.action_net.weight.zero_()
            model.policy.action_net.bias.zero_()
            model.policy.log_std.fill_(float(log_std))


@dataclass(frozen=True)
class ResidualSettings:
    """The YAML's ``residual: {base, scale, gate, turn, cost, fail_penalty, block_episodes, hold_steps, log_std}``:
    train a residual on a frozen base instead of a policy of its own (``train.py``).

    :param base: the frozen base model's path (a relative one from the working directory, else from the
        checkout); the run keeps a copy, ``residual_base.zip``, which its saved models name
    :param scale: the residual's bound, a fraction of the action range, in (0, 2]
    :param gate: where it acts, one of :data:`GATES`
    :param turn: whether it may turn the tool: true, false or ``"holding"`` (:func:`combine`)
    :param cost: reward lost per squared change to the base's motion (:class:`ResidualEnv`), >= 0
    :param fail_penalty: reward lost by an episode that ends unplaced (:class:`agents.shaping.FailurePenalty`)
    :param block_episodes: each placed block ends the learner's episode (:class:`agents.block_episodes.BlockEpisodes`)
    :param hold_steps: env steps the policy is held at residual zero while the value function learns
        (:class:`agents.finetune.HoldPolicy`)
    :param log_std: the policy's log-std at the start (:func:`zero_residual_actor`)
    """

    base: str
    scale: float = 1.0
    gate: str = "speed_off_tower"
    turn: bool | str = True
    cost: float = 0.0
    fail_penalty: float = 0.0
    block_episodes: bool = False
    hold_steps: int = 0
    log_std: float = -1.0

    def __post_init__(self) -> None:
        if not isinstance(self.base, str) or not self.base:
            raise ValueError(f"residual.base must be the path of the base model, got {self.base!r}")
        _check_scale(self.scale)
        _check_gate(self.gate)
        _check_turn(self.turn, "residual.turn")
        for name, high in (("cost", 1e6), ("fail_penalty", 1e6)):
            value = getattr(self, name)
            if not (is_finite_number(value) and 0.0 <= value <= high):
                raise ValueError(f"residual.{name} must be a number in [0, {high:g}], got {value!r}")
        _check_flag(self.block_episodes, "residual.block_episodes")
        check_int_setting("residual", "hold_steps", self.hold_steps, 0, 10**9)
        if not (is_finite_number(self.log_std) and -10.0 <= self.log_std <= 2.0):
            raise ValueError(f"residual.log_std must be a number in [-10, 2], got {self.log_std!r}")

    @classmethod
    def from_yaml(cls, entry: dict | None) -> ResidualSettings | None:
        """From the YAML's ``residual`` entry (absent: None, no residual)."""
        return None if entry is None else settings_from_yaml(cls, entry, "residual")


def residual_env(env: gym.Env, base, settings: ResidualSettings) -> ResidualEnv:
    """``env`` as the residual trains in it: the failure penalty and the per-block episodes that
    ``settings`` asks for, inside :class:`ResidualEnv` on the frozen policy ``base``."""
    if settings.fail_penalty:
        env = FailurePenalty(env, settings.fail_penalty)
    if settings.block_episodes:
        env = BlockEpisodes(env)
    return ResidualEnv(env, base, settings.scale, settings.gate, settings.cost, settings.turn)


def save_residual(model, path: str | Path, base: str | Path, scale: float, gate: str = "none",
                  turn: bool | str = True) -> Path:
    """Save a trained residual so that :func:`agents.policies.load_policy` (and so ``jenga-evaluate``) loads
    it as the combined policy: the model's file carries its base's path (relative to the residual's own
    folder when the base lies there or below), its scale, its gate and whether it turns the tool. Written
    atomically.

    :return: the written path
    """
    path = Path(path).with_suffix(".zip")
    base = Path(base).resolve()
    try:
        base_ref = str(base.relative_to(path.parent.resolve()))
    except ValueError:
        base_ref = str(base)
    model.residual_settings = {"base": base_ref, "scale": _check_scale(scale), "gate": _check_gate(gate),
                               "turn": _check_turn(turn, "the residual's turn")}
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, model.save)
    return path


def residual_base(model, path: str | Path) -> Path:
    """Where the base of a residual ``model`` loaded from ``path`` (saved by :func:`save_residual`) lies."""
    base = Path(model.residual_settings["base"])
    return base if base.is_absolute() else Path(path).parent / base
