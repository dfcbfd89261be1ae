"""A trained model's deterministic action for one observation, without SB3's per-call overhead.

``model.predict`` deep-copies the observation dict, checks each entry for a batch dimension, switches the
policy's training mode and builds its tensors under ``no_grad``, and SAC's actor builds its action distribution
only to take its mode; for the small networks here that is half the call (0.71 ms against 0.36 ms on this path
for the shipped SAC clone, ``bench/policy_build.py``). Every evaluation, DAgger round and recording that a model
drives pays it once per step. :class:`LeanPredictor` does the same arithmetic (the
policy's own ``_predict`` and its own action unscaling) with only what one observation needs, under
``torch.inference_mode``: its actions are bit-identical to ``model.predict(obs, deterministic=True)``
(tested), and anything else (a batch, a stochastic call) goes to ``model.predict`` unchanged.
"""

from __future__ import annotations

import numpy as np

__all__ = ["LeanPredictor", "lean"]


class LeanPredictor:
    """``predict`` of an SB3 model, fast for a single observation with ``deterministic=True``.

    Other attributes are the model's (``predict`` is the only one that differs).

    :param model: a loaded Stable-Baselines3 (or sb3-contrib) model whose policy has a Box action space
    """

    def __init__(self, model):
        self.model = model
        policy = model.policy
        self._policy = policy
        space = policy.observation_space
        self._shapes = ({key: sub.shape for key, sub in space.spaces.items()} if hasattr(space, "spaces")
                        else None)
        self._obs_shape = space.shape
        self._action_shape = policy.action_space.shape
        self._low, self._high = policy.action_space.low, policy.action_space.high
        self._act = self._squashed_gaussian_mode if _is_squashed_gaussian(policy) else self._policy_predict

    def _policy_predict(self, obs):
        return self._policy._predict(obs, deterministic=True)

    def _squashed_gaussian_mode(self, obs):
        # SAC's and TQC's actor: the mode of its tanh-squashed Gaussian is tanh(mean), which the policy
        # reaches only after building the distribution object (a third of its call); the same tensors here.
        import torch  # loaded with SB3 by now (kept off the instance, which then pickles)

        actor = self._policy.actor
        return torch.tanh(actor.mu(actor.latent_pi(actor.extract_features(obs, actor.features_extractor))))

    def __getattr__(self, name: str):
        if name == "model":  # not set yet (e.g. while unpickling): no recursion
            raise AttributeError(name)
        return getattr(self.model, name)

    def _single(self, observation) -> bool:
        """Whether ``observation`` is one unbatched observation of the policy's space."""
        if self._shapes is None:
            return not isinstance(observation, dict) and np.shape(observation) == self._obs_shape
        return (isinstance(observation, dict) and observation.keys() == self._shapes.keys()
                and all(np.shape(observation[key]) == shape for key, shape in self._shapes.items()))

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = False):
        """As ``model.predict``; the fast path serves one observation with ``deterministic=True``."""
        if not deterministic or state is not None or not self._single(observation):
            return self.model.predict(observation, state, episode_start, deterministic)
        import torch

        policy = self._policy
        if policy.training:  # as predict does first; set_training_mode walks every module, so only when needed
            policy.set_training_mode(False)
        with torch.inference_mode():
            if self._shapes is None:
                obs = torch.as_tensor(np.asarray(observation)).reshape(1, *self._obs_shape)
            else:
                obs = {key: torch.as_tensor(np.asarray(observation[key])).reshape(1, *shape)
                       for key, shape in self._shapes.items()}
            actions = self._act(obs)
        actions = actions.numpy().reshape((-1, *self._action_shape))
        # As BasePolicy.predict: a squashed policy's actions are unscaled, any other's clipped.
        actions = policy.unscale_action(actions) if policy.squash_output else np.clip(actions, self._low, self._high)
        return actions.squeeze(axis=0), state


def _is_squashed_gaussian(policy) -> bool:
    """Whether the policy's actor is SAC's (or TQC's): latent_pi, mu, a squashed Gaussian without gSDE."""
    from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution

    actor = getattr(policy, "actor", None)
    return (isinstance(getattr(actor, "action_dist", None), SquashedDiagGaussianDistribution)
            and not getattr(actor, "use_sde", True) and hasattr(actor, "latent_pi") and hasattr(actor, "mu")
            and not hasattr(actor, "member_dist_params"))  # an ensemble's mode is its heads' mean, not its first's


def lean(policy):
    """``policy`` with :class:`LeanPredictor`'s ``predict`` if it is an SB3 model, else ``policy`` itself."""
    if isinstance(policy, LeanPredictor) or not hasattr(getattr(policy, "policy", None), "_predict"):
        return policy
    return LeanPredictor(policy)
