"""Online RL from an actor cloned from demonstrations, without washing the clone out.

A cloned actor meets a critic that knows nothing: the first actor updates follow the gradient
of a random Q function and, on this task, took the clone from 100% to 0% success within 5 000
steps. :class:`DemoAnchor` is a Stable-Baselines3 callback that

1. holds the actor at the clone for the first ``hold_steps`` steps (the algorithm's actor
   updates are undone before every rollout) while the critic, and SAC's entropy coefficient,
   learn from the clone's own experience; then
2. follows each of the algorithm's gradient steps with ``bc_steps`` behaviour-cloning steps of
   the actor's own optimiser on a batch of demonstrations, so the actor improves on the critic
   but stays near what the expert does (an alternating form of TD3+BC's summed loss, which
   leaves SB3's training loop as it is).
"""

from __future__ import annotations

import copy

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from agents.cloning import BehaviourCloning
from jenga_gym.validation import is_int_in

__all__ = ["DemoAnchor", "HoldPolicy"]


class DemoAnchor(BaseCallback):
    """Hold, then anchor, an off-policy actor to demonstrations (module docstring).

    :param cloning: the behaviour-cloning loss on the demonstrations
    :param hold_steps: env steps (counted from 0, a resumed run included) during which the actor
        stays as it was at the start of training
    :param bc_steps: behaviour-cloning steps after each gradient step of the algorithm (0: none)
    :param batch_size: demonstrations per behaviour-cloning step
    :param seed: of the batch sampling
    """

    def __init__(self, cloning: BehaviourCloning, hold_steps: int = 0, bc_steps: int = 1, batch_size: int = 256,
                 seed: int = 0):
        super().__init__()
        for name, value in (("hold_steps", hold_steps), ("bc_steps", bc_steps), ("batch_size", batch_size)):
            if not is_int_in(value, int(name == "batch_size")):
                raise ValueError(f"{name} must be an int >= {int(name == 'batch_size')}, got {value!r}")
        self.cloning = cloning
        self.hold_steps, self.bc_steps, self.batch_size = int(hold_steps), int(bc_steps), int(batch_size)
        self._rng = np.random.default_rng(seed)
        self.bc_updates = 0
        self.last_bc_loss = float("nan")

    def _actor_modules(self) -> dict:
        parts = {"actor": self.model.actor, "actor_optimizer": self.model.actor.optimizer}
        if getattr(self.model, "actor_target", None) is not None:
            parts["actor_target"] = self.model.actor_target
        return parts

    def _on_training_start(self) -> None:
        self._held = {name: copy.deepcopy(part.state_dict()) for name, part in self._actor_modules().items()}
        self._seen_updates = self.model._n_updates

    def _restore(self) -> None:
        for name, part in self._actor_modules().items():
            part.load_state_dict(self._held[name])

    def _on_training_end(self) -> None:
        if self.num_timesteps < self.hold_steps:  # learn() ends with a gradient step: undo it too
            self._restore()

    def _on_rollout_start(self) -> None:
        new_updates = self.model._n_updates - self._seen_updates
        self._seen_updates = self.model._n_updates
        if self.num_timesteps < self.hold_steps:
            self._restore()
            return
        if new_updates <= 0 or self.bc_steps == 0:
            return
        self.model.policy.set_training_mode(True)
        optimizer = self.model.actor.optimizer
        losses = [self.cloning.step(optimizer, self._rng.integers(0, len(self.cloning), self.batch_size))
                  for _ in range(new_updates * self.bc_steps)]
        self.model.policy.set_training_mode(False)
        self.bc_updates += len(losses)
        self.last_bc_loss = float(np.mean(losses))
        self.logger.record("train/bc_loss", self.last_bc_loss)

    def _on_step(self) -> bool:
        return True


class HoldPolicy(BaseCallback):
    """An on-policy (PPO) warm-up: the policy's own weights, and its log-std, get no gradient for the first
    ``steps`` env steps, so the value function learns the starting policy's returns before its advantages
    move the policy. The shared features, if any, still learn with the value function.

    :param steps: env steps (counted from 0, a resumed run included) the policy is held
    """

    def __init__(self, steps: int):
        super().__init__()
        if not is_int_in(steps, 0):
            raise ValueError(f"hold steps must be an int >= 0, got {steps!r}")
        self.steps, self.held = int(steps), False

    def _policy_parameters(self) -> list:
        policy = self.model.policy
        return [policy.log_std, *policy.action_net.parameters(), *policy.mlp_extractor.policy_net.parameters()]

    def _set(self, trainable: bool) -> None:
        for parameter in self._policy_parameters():
            parameter.requires_grad_(trainable)
        self.held = not trainable

    def _on_training_start(self) -> None:
        self._set(self.num_timesteps >= self.steps)

    def _on_step(self) -> bool:
        if self.held and self.num_timesteps >= self.steps:
            self._set(True)
        return True
