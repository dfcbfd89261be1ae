"""An ensemble of SAC actors that acts as one: the policy of a clone made of several clones.

Behaviour clones of one dataset, each from its own initial weights, make different small errors; in joint mode
those errors decide whether a whole build stalls or knocks the tower (one head per training seed built 3/20,
14/20 and 0/20 whole towers, three heads as one 12/20, 18/20 and 15/20: results/sweeps/sac_joint_ensemble).
:class:`EnsembleSACPolicy` is SAC's ``MultiInputPolicy`` whose actor holds ``ensemble_size``
independent heads (each SAC's MLP, mean and log-std layers) on the shared, parameter-free features, and acts
with the mean of their squashed actions. Behaviour cloning (:class:`agents.cloning.BehaviourCloning`) fits
every head to the labels on its own; everything else (SB3's ``predict``, saving and loading, DAgger, the
evaluations) sees one actor. In a hyperparameter file::

    policy: agents.ensemble.EnsembleSACPolicy
    policy_kwargs: {ensemble_size: 3, net_arch: [256, 256, 256], features_extractor_class: ...}
"""

from __future__ import annotations

from typing import Any

import torch as th
from stable_baselines3.common.torch_layers import create_mlp
from stable_baselines3.sac.policies import LOG_STD_MAX, LOG_STD_MIN, Actor, MultiInputPolicy
from torch import nn

__all__ = ["EnsembleActor", "EnsembleSACPolicy"]

_EDGE = 1e-6  # the mean squashed action is pulled this far inside (-1, 1) so that atanh stays finite


class _Head(nn.Module):
    """One member's layers, built as SAC's ``Actor`` builds its own (without gSDE)."""

    def __init__(self, features_dim: int, net_arch: list[int], action_dim: int, activation_fn: type[nn.Module]):
        super().__init__()
        self.latent_pi = nn.Sequential(*create_mlp(features_dim, -1, net_arch, activation_fn))
        last = net_arch[-1] if net_arch else features_dim
        self.mu = nn.Linear(last, action_dim)
        self.log_std = nn.Linear(last, action_dim)

    def forward(self, features: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        latent = self.latent_pi(features)
        return self.mu(latent), th.clamp(self.log_std(latent), LOG_STD_MIN, LOG_STD_MAX)


class EnsembleActor(Actor):
    """SAC's actor with ``ensemble_size`` heads: the first is the actor's own layers, the others
    ``extra_heads``. Its Gaussian (before the squash) has the mean whose squash is the heads' mean
    squashed action, and the heads' mean log-std. The other parameters are SAC's ``Actor``'s; gSDE is not
    supported.

    :param ensemble_size: number of heads, >= 1
    """

    def __init__(self, *args, ensemble_size: int = 3, **kwargs):
        if isinstance(ensemble_size, bool) or not isinstance(ensemble_size, int) or ensemble_size < 1:
            raise ValueError(f"ensemble_size must be an integer >= 1, got {ensemble_size!r}")
        super().__init__(*args, **kwargs)
        if self.use_sde:
            raise ValueError("EnsembleActor does not support gSDE (use_sde=True)")
        self.ensemble_size = ensemble_size
        action_dim = self.mu.out_features
        self.extra_heads = nn.ModuleList(
            _Head(self.features_dim, self.net_arch, action_dim, self.activation_fn) for _ in range(ensemble_size - 1))

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "ensemble_size": self.ensemble_size}

    def member_dist_params(self, obs) -> tuple[th.Tensor, th.Tensor]:
        """Every head's Gaussian parameters, (ensemble_size, batch, actions) each: (means, log-stds)."""
        features = self.extract_features(obs, self.features_extractor)
        latent = self.latent_pi(features)
        means = [self.mu(latent)]
        log_stds = [th.clamp(self.log_std(latent), LOG_STD_MIN, LOG_STD_MAX)]
        for head in self.extra_heads:
            mean, log_std = head(features)
            means.append(mean)
            log_stds.append(log_std)
        return th.stack(means), th.stack(log_stds)

    def get_action_dist_params(self, obs) -> tuple[th.Tensor, th.Tensor, dict[str, th.Tensor]]:
        means, log_stds = self.member_dist_params(obs)
        squashed = th.tanh(means).mean(dim=0).clamp(-1.0 + _EDGE, 1.0 - _EDGE)
        return th.atanh(squashed), log_stds.mean(dim=0), {}


class EnsembleSACPolicy(MultiInputPolicy):
    """SAC's ``MultiInputPolicy`` with an :class:`EnsembleActor` (the critics are SAC's own). The other
    parameters are ``MultiInputPolicy``'s.

    :param ensemble_size: number of actor heads, >= 1
    """

    def __init__(self, *args, ensemble_size: int = 3, **kwargs):
        self.ensemble_size = ensemble_size  # make_actor, called by the parent's constructor, reads it
        super().__init__(*args, **kwargs)

    def make_actor(self, features_extractor=None) -> EnsembleActor:
        actor_kwargs = self._update_features_extractor(self.actor_kwargs, features_extractor)
        return EnsembleActor(ensemble_size=self.ensemble_size, **actor_kwargs).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "ensemble_size": self.ensemble_size}
