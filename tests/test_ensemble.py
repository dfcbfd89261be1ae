"""EnsembleSACPolicy: several SAC actor heads that act as their mean, each cloned on its own."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3 import SAC

import jenga_gym  # noqa: F401
from agents.cloning import clone_actions, reinitialise_actor
from agents.ensemble import EnsembleActor, EnsembleSACPolicy
from agents.features import JengaFeatures
from agents.inference import lean

torch.set_num_threads(1)


def _model(ensemble_size: int = 3, seed: int = 0) -> SAC:
    env = gym.make("JengaTower-v0", action_mode="joint", start_layers=17, steps_per_block=60)
    return SAC(EnsembleSACPolicy, env, buffer_size=100, device="cpu", seed=seed,
               policy_kwargs={"ensemble_size": ensemble_size, "net_arch": [32, 32],
                              "features_extractor_class": JengaFeatures})


def _observations(model: SAC, n: int = 64, seed: int = 0) -> dict[str, np.ndarray]:
    """Observations of a short random walk, as a batch."""
    env = model.get_env()
    env.seed(seed)
    obs, batch = env.reset(), []
    for _ in range(n):
        batch.append({k: v[0] for k, v in obs.items()})
        obs, *_ = env.step(np.array([env.action_space.sample()]))
    return {k: np.stack([o[k] for o in batch]) for k in batch[0]}


def _head_actions(model: SAC, obs: dict[str, np.ndarray]) -> np.ndarray:
    """(heads, batch, actions): each head's deterministic action, in the env's units."""
    with torch.no_grad():
        means, _ = model.policy.actor.member_dist_params(model.policy.obs_to_tensor(obs)[0])
    return np.stack([model.policy.unscale_action(np.tanh(m.numpy())) for m in means])


def test_the_policy_acts_with_the_mean_of_its_heads():
    model = _model(3)
    obs = _observations(model)
    heads = _head_actions(model, obs)
    assert heads.shape[0] == 3
    assert np.abs(heads[0] - heads[1]).max() > 1e-3  # heads start from their own weights
    actions, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose(actions, heads.mean(axis=0), atol=1e-5)


def test_the_lean_predictor_matches_predict_and_save_load_keeps_the_heads(tmp_path):
    model = _model(2)
    obs = _observations(model, n=8)
    one = {k: v[3] for k, v in obs.items()}
    expected, _ = model.predict(one, deterministic=True)
    fast, _ = lean(model).predict(one, deterministic=True)
    np.testing.assert_array_equal(fast, expected)  # the mean, not the first head's action
    assert np.abs(_head_actions(model, obs)[0][3] - expected).max() > 1e-4
    model.save(tmp_path / "ensemble.zip")
    loaded = SAC.load(tmp_path / "ensemble.zip", device="cpu")
    assert isinstance(loaded.policy.actor, EnsembleActor) and loaded.policy.actor.ensemble_size == 2
    np.testing.assert_array_equal(loaded.predict(one, deterministic=True)[0], expected)


def test_cloning_fits_every_head_and_reinitialising_resets_them_all():
    model = _model(3)
    obs = _observations(model, n=128)
    rng = np.random.default_rng(0)
    labels = np.clip(rng.normal(0.0, 0.3, (128, 6)), -1, 1).astype(np.float32)
    labels[:, :5] = np.tanh(obs["observation"][:, :5] * 3.0)  # a function of the observation to fit
    before = ((_head_actions(model, obs) - labels) ** 2).mean(axis=(1, 2))
    clone_actions(model, obs, labels, epochs=200, seed=0)
    after = ((_head_actions(model, obs) - labels) ** 2).mean(axis=(1, 2))
    assert (after < 0.5 * before).all(), (before, after)  # each head learned, not only their mean
    reinitialise_actor(model, seed=1)
    again = ((_head_actions(model, obs) - labels) ** 2).mean(axis=(1, 2))
    assert (again > 2 * after).all()


@pytest.mark.parametrize("size", [0, -1, 2.5, True])
def test_a_bad_ensemble_size_is_refused(size):
    with pytest.raises(ValueError, match=f"ensemble_size must be an integer >= 1, got {size!r}"):
        _model(size)
