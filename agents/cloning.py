"""Starting an off-policy SB3 agent from demonstrations: replay-buffer seeding and behaviour cloning.

:func:`fill_replay_buffer` adds the demonstrations (:mod:`agents.dataset`) to an SB3 off-policy
model's ``DictReplayBuffer`` or ``HerReplayBuffer`` episode by episode, and :func:`pretrain_policy`
behaviour-clones the actor (SAC, TD3, DDPG, TQC) on the expert's actions (:func:`demo_labels`);
:class:`BehaviourCloning` is the loss, which :class:`agents.finetune.DemoAnchor` also steps during
online RL::

    model = SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer)
    demos = load_demos("out/demos")
    fill_replay_buffer(model, demos)
    pretrain_policy(model, demos, epochs=20)
    model.learn(100_000)
"""

from __future__ import annotations

import inspect
import math
import os
import sys
import warnings
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3.common.buffers import DictReplayBuffer
from stable_baselines3.her.her_replay_buffer import HerReplayBuffer
from tqdm import tqdm

from agents.dataset import as_episodes, to_transitions

__all__ = ["SUCTION_LOSSES", "fill_replay_buffer", "demo_labels", "auxiliary_labels", "pretrain_policy",
           "BehaviourCloning", "clone_actions", "reinitialise_actor"]


# -- replay buffer -------------------------------------------------------------------------------
def fill_replay_buffer(model, demos, root: str | os.PathLike | None = None) -> int:
    """Add every transition of the demonstrations to an SB3 off-policy model's replay buffer.

    Works for ``DictReplayBuffer`` and ``HerReplayBuffer`` with one environment (``n_envs=1``).
    Episodes go in one after another, each ending with ``done=True``, and with
    ``"TimeLimit.truncated"`` in the info when it was truncated (not terminated), as SB3 stores
    them; each transition's info holds the :data:`agents.dataset.INFO_KEYS` of its next observation.

    :param demos: episodes from :func:`agents.dataset.load_demos`, or a dataset's path or id
    :return: transitions added
    """
    buffer = getattr(model, "replay_buffer", None)
    if not isinstance(buffer, DictReplayBuffer):
        raise TypeError(f"the model needs a DictReplayBuffer or HerReplayBuffer, it has {type(buffer).__name__}")
    if buffer.n_envs != 1:
        raise ValueError(f"fill_replay_buffer needs a replay buffer of one environment, this one has {buffer.n_envs}")
    episodes = as_episodes(demos, root)
    for ep in episodes:
        _check_shapes(ep.observations, ep.actions, {k: tuple(s) for k, s in buffer.obs_shape.items()},
                      buffer.action_dim)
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


# -- behaviour cloning ---------------------------------------------------------------------------
def demo_labels(data: dict[str, Any]) -> np.ndarray:
    """The actions to imitate in :func:`agents.dataset.to_transitions` output: the expert's labels
    of a noisy (DART) recording, else the executed actions."""
    labels = data["info"].get("expert_action")
    return data["action"] if labels is None else np.asarray(labels, dtype=np.float32)


# How the suction command (the last action entry, a two-way choice) is fitted: "mse", as the motion, on
# tanh(mean); "logistic", cross-entropy on the logit 2 mean (tanh(m) = 2 sigmoid(2 m) - 1). With labels of
# exactly +-1 the MSE drives the mean without bound, where tanh's slope vanishes, so a rare label (the release,
# a step or two of each episode) barely moves a policy that holds on everywhere else: the cross-entropy's
# gradient is the error itself.
SUCTION_LOSSES = ("mse", "logistic")


def auxiliary_labels(model, demos) -> np.ndarray | None:
    """The targets of the actor's auxiliary head (its features extractor's ``auxiliary_targets`` of each
    transition's state observation, in :func:`agents.dataset.to_transitions` order), or None when the extractor
    has none. ``demos`` must be the episodes as recorded (``obs_mode="state+rgbd"``), before
    :func:`agents.dataset.fit_observations` cuts the state away."""
    actor = getattr(model.policy, "actor", None)
    targets = getattr(type(getattr(actor, "features_extractor", None)), "auxiliary_targets", None)
    if targets is None:
        return None
    return np.concatenate([targets(ep.observations["observation"][:-1]) for ep in as_episodes(demos)])


def pretrain_policy(model, demos, epochs: int = 10, batch_size: int = 256, learning_rate: float = 1e-3,
                    normalizer=None, seed: int = 0, root: str | os.PathLike | None = None,
                    exploration_std: float | None = 0.1) -> list[float]:
    """Behaviour cloning: fit the actor's deterministic action to the demonstrated ones (MSE),
    the expert's labels where the recording has them (:func:`demo_labels`).

    For SB3's SAC, TD3, DDPG and sb3-contrib's TQC (``model.policy.actor``), with a fresh Adam
    optimiser so the model's own optimiser state is untouched; TD3/DDPG's target actor is synced.

    :param demos: episodes from :func:`agents.dataset.load_demos`, or a dataset's path or id
    :param normalizer: a ``VecNormalize`` whose ``normalize_obs`` to apply, if training uses one
    :param exploration_std: see :func:`clone_actions`
    :return: mean loss of each epoch
    """
    data = to_transitions(as_episodes(demos, root), next_observations=False)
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
    :param auxiliary: (N, K) targets of the features extractor's auxiliary head (``auxiliary_size`` outputs,
        its forward's estimate kept as ``last_auxiliary``, its loss weighed by ``auxiliary_weight``, as
        :class:`agents.pixels.PixelFeatures` has), fitted by MSE beside the actions; None: no auxiliary loss
    :param suction_loss: ``"mse"`` or ``"logistic"`` (:data:`SUCTION_LOSSES`; a stochastic actor's only): the
        suction entry's loss, in place of its share of the MSE
    """

    def __init__(self, model, observations: dict[str, np.ndarray], actions: np.ndarray,
                 exploration_std: float | None = 0.1, auxiliary: np.ndarray | None = None,
                 suction_loss: str = "mse"):
        policy = model.policy
        self.actor = getattr(policy, "actor", None)
        if self.actor is None:
            raise TypeError("behaviour cloning needs an off-policy actor (SAC, TD3, DDPG, TQC), "
                            f"not {type(model).__name__}")
        _check_shapes(observations, actions, {k: tuple(s.shape) for k, s in policy.observation_space.spaces.items()},
                      int(np.prod(policy.action_space.shape)))
        self.policy, self.observations = policy, observations
        target = np.asarray(actions, dtype=np.float32)
        self.targets = policy.scale_action(target).astype(np.float32) if policy.squash_output else target
        self.stochastic = hasattr(self.actor, "get_action_dist_params") and exploration_std is not None
        if self.stochastic and not exploration_std > 0:
            raise ValueError(f"exploration_std must be > 0 or None, got {exploration_std!r}")
        self.log_std_target = math.log(exploration_std) if self.stochastic else None
        if suction_loss not in SUCTION_LOSSES:
            raise ValueError(f"suction_loss must be one of {list(SUCTION_LOSSES)}, got {suction_loss!r}")
        if suction_loss == "logistic" and not self.stochastic:
            raise ValueError("suction_loss 'logistic' fits the pre-tanh mean of a stochastic actor (SAC, TQC) with "
                             f"exploration_std set; {type(model).__name__}'s actor has none")
        self.suction_loss = suction_loss
        self._deterministic = ({"deterministic": True}
                               if "deterministic" in inspect.signature(self.actor.forward).parameters else {})
        self.auxiliary = None
        if auxiliary is not None:
            size = getattr(self.actor.features_extractor, "auxiliary_size", None)
            if size is None:
                raise TypeError(f"auxiliary targets need a features extractor with an auxiliary head, the actor's is "
                                f"{type(self.actor.features_extractor).__name__}")
            self.auxiliary = np.asarray(auxiliary, dtype=np.float32)
            if self.auxiliary.shape != (len(self.targets), size):
                raise ValueError(f"auxiliary targets of shape {self.auxiliary.shape} do not fit {len(self.targets)} "
                                 f"actions and the head's {size} outputs")

    def __len__(self) -> int:
        return len(self.targets)

    def loss(self, idx: np.ndarray):
        """(total loss, action MSE) on the pairs ``idx``, as torch scalars with gradients."""
        obs_t, _ = self.policy.obs_to_tensor({k: v[idx] for k, v in self.observations.items()})
        target = th.as_tensor(self.targets[idx], device=self.policy.device)
        if not self.stochastic:
            action_loss = F.mse_loss(self.actor(obs_t, **self._deterministic), target)
            return action_loss + self._auxiliary_loss(idx), action_loss
        members = getattr(self.actor, "member_dist_params", None)
        if members is not None:  # an ensemble (agents.ensemble): every head fits the labels on its own
            mean, log_std = members(obs_t)
            target = target.expand_as(mean)
        else:
            mean, log_std, _ = self.actor.get_action_dist_params(obs_t)
        action_loss = F.mse_loss(th.tanh(mean), target)
        fitted = action_loss
        if self.suction_loss == "logistic":  # the motion's MSE, and the suction's cross-entropy in its place
            motion = F.mse_loss(th.tanh(mean[..., :-1]), target[..., :-1])
            suction = F.binary_cross_entropy_with_logits(2.0 * mean[..., -1], (target[..., -1] > 0).float())
            n = mean.shape[-1]
            fitted = motion * (n - 1) / n + suction / n
        std_loss = 0.1 * F.mse_loss(log_std, th.full_like(log_std, self.log_std_target))
        return fitted + std_loss + self._auxiliary_loss(idx), action_loss

    def _auxiliary_loss(self, idx: np.ndarray):
        """MSE of the auxiliary head's estimate in the forward just taken (0 without auxiliary targets)."""
        if self.auxiliary is None:
            return 0.0
        extractor = self.actor.features_extractor
        target = th.as_tensor(self.auxiliary[idx], device=self.policy.device)
        return extractor.auxiliary_weight * F.mse_loss(extractor.last_auxiliary, target)

    def step(self, optimizer, idx: np.ndarray) -> float:
        """One gradient step of ``optimizer`` on the pairs ``idx``; :return: their action MSE"""
        loss, action_loss = self.loss(idx)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        return float(action_loss.item())


def reinitialise_actor(model, seed: int) -> None:
    """Give an off-policy SB3 model's actor (and its target, TD3's and DDPG's) new initial weights, drawn from
    ``seed`` by each layer's own initialiser, as a newly made model's; the global torch RNG is left as it was."""
    actor = getattr(model.policy, "actor", None)
    if actor is None:
        raise TypeError(f"reinitialising needs an off-policy actor (SAC, TD3, DDPG, TQC), not {type(model).__name__}")
    with th.random.fork_rng(devices=[]):
        th.manual_seed(seed)
        for module in actor.modules():
            if module is not actor and hasattr(module, "reset_parameters"):
                module.reset_parameters()
    if getattr(model, "actor_target", None) is not None:
        model.actor_target.load_state_dict(actor.state_dict())


def clone_actions(model, observations: dict[str, np.ndarray], actions: np.ndarray, epochs: int = 10,
                  batch_size: int = 256, learning_rate: float = 1e-3, seed: int = 0,
                  exploration_std: float | None = 0.1, auxiliary: np.ndarray | None = None,
                  progress: bool = False, suction_loss: str = "mse") -> list[float]:
    """Fit the actor of an off-policy SB3 model to (observation, action) pairs
    (:class:`BehaviourCloning`, with its ``auxiliary`` targets and ``suction_loss``), with a fresh Adam optimiser; with
    ``progress``, a bar of the epochs and their loss on stderr (a camera policy's cloning takes most of an hour).

    The learning rate steps down to 1/3 after half the epochs and to 1/10 after three quarters:
    the last millimetres of a placement are small differences of action that a large step keeps
    jumping over.

    :return: mean action MSE of each epoch
    """
    cloning = BehaviourCloning(model, observations, actions, exploration_std, auxiliary, suction_loss)
    optimizer = th.optim.Adam(cloning.actor.parameters(), lr=learning_rate)
    rng = np.random.default_rng(seed)
    n = len(cloning)
    losses = []
    model.policy.set_training_mode(True)
    bar = tqdm(total=epochs, desc="cloning", unit="epoch", disable=not progress, file=sys.stderr, dynamic_ncols=True)
    try:
        for epoch in range(epochs):
            scale = 1.0 if epoch < epochs // 2 else 1 / 3 if epoch < 3 * epochs // 4 else 0.1
            for group in optimizer.param_groups:
                group["lr"] = learning_rate * scale
            order, total = rng.permutation(n), 0.0
            for start in range(0, n, batch_size):
                idx = order[start:start + batch_size]
                total += cloning.step(optimizer, idx) * len(idx)
            losses.append(total / n)
            bar.set_postfix(loss=f"{losses[-1]:.4f}")
            bar.update()
    finally:
        bar.close()
        model.policy.set_training_mode(False)
    if getattr(model, "actor_target", None) is not None:
        model.actor_target.load_state_dict(cloning.actor.state_dict())
    return losses
