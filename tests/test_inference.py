"""agents.inference: the lean one-observation predict gives model.predict's actions to the bit."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import jenga_gym  # noqa: F401,E402
from agents.inference import LeanPredictor, lean  # noqa: E402
from agents.policies import load_policy  # noqa: E402
from agents.scripted import ScriptedExpert  # noqa: E402

MODELS = Path(__file__).resolve().parent.parent / "models"


def _observations(env, n=60, seed=5):
    """Observations of an expert episode: the states a model is asked about."""
    expert = ScriptedExpert.for_env(env)
    obs, _ = env.reset(seed=seed)
    seen = []
    for _ in range(n):
        seen.append(obs)
        obs, _, terminated, truncated, _ = env.step(expert.predict(obs)[0])
        if terminated or truncated:
            obs, _ = env.reset()
    return seen


def _same_actions(model, observations):
    fast = lean(model)
    assert isinstance(fast, LeanPredictor)
    for obs in observations:
        expected = model.predict(obs, deterministic=True)[0]
        got = fast.predict(obs, deterministic=True)[0]
        assert got.dtype == expected.dtype and got.shape == expected.shape
        np.testing.assert_array_equal(got, expected)


@pytest.mark.parametrize("mode, name", [("cartesian", "bc_sac_JengaTower-v0.zip"),
                                        ("joint", "bc_sac_joint_JengaTower-v0.zip"),
                                        ("cartesian", "td3_bc_20k_online_JengaTower-v0.zip")])
def test_shipped_models_act_bit_identically(mode, name):
    env = gym.make("JengaTower-v0", action_mode=mode)
    model = load_policy(str(MODELS / name), env)
    _same_actions(model, _observations(env))
    env.close()


@pytest.mark.parametrize("algo", ["ppo", "tqc"])
def test_other_algorithms_act_bit_identically(algo):
    from agents.policies import algo_class

    env = gym.make("JengaTower-v0")
    kwargs = {"n_steps": 8, "batch_size": 8} if algo == "ppo" else {"buffer_size": 10}
    model = algo_class(algo)("MultiInputPolicy", env, seed=1, device="cpu", **kwargs)
    _same_actions(model, _observations(env, n=20))
    env.close()


def test_a_model_left_in_training_mode_is_switched_to_eval_as_predict_does():
    env = gym.make("JengaTower-v0")
    model = load_policy(str(MODELS / "bc_sac_JengaTower-v0.zip"), env)
    model.policy.set_training_mode(True)
    obs, _ = env.reset(seed=0)
    lean(model).predict(obs, deterministic=True)
    assert not model.policy.training and not model.policy.actor.training
    env.close()


def test_batches_stochastic_calls_and_attributes_go_to_the_model():
    env = gym.make("JengaTower-v0")
    model = load_policy(str(MODELS / "bc_sac_JengaTower-v0.zip"), env)
    fast = lean(model)
    assert lean(fast) is fast and fast.num_timesteps == model.num_timesteps
    observations = _observations(env, n=4)
    batch = {key: np.stack([o[key] for o in observations]) for key in observations[0]}
    expected = model.predict(batch, deterministic=True)[0]
    np.testing.assert_array_equal(fast.predict(batch, deterministic=True)[0], expected)
    model.set_random_seed(3)
    a = fast.predict(observations[0], deterministic=False)[0]
    model.set_random_seed(3)
    np.testing.assert_array_equal(a, model.predict(observations[0], deterministic=False)[0])
    assert lean(ScriptedExpert.for_env(env)).__class__ is ScriptedExpert  # not a model: unchanged
    env.close()


def test_it_pickles_with_its_model():
    import pickle

    env = gym.make("JengaTower-v0")
    model = load_policy(str(MODELS / "bc_sac_JengaTower-v0.zip"), env)
    obs, _ = env.reset(seed=1)
    again = pickle.loads(pickle.dumps(lean(model)))
    np.testing.assert_array_equal(again.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])
    env.close()


def test_the_shipped_camera_policy_acts_in_its_yamls_environment():
    # The pixel policy reads only images, the proprioception and the goal: made with the YAML's env_kwargs
    # (two 64 px RGB-D cameras), the environment gives it the observation it was trained on.
    import yaml

    hyperparams = yaml.safe_load((MODELS.parent / "hyperparams" / "sac_pixels.yml").read_text())["JengaTower-v0"]
    env = gym.make("JengaTower-v0", **hyperparams["env_kwargs"])
    model = load_policy(str(MODELS / "bc_dagger4_sac_pixels_JengaTower-v0.zip"), env)
    obs, _ = env.reset(seed=3)
    seen = []
    for _ in range(10):  # the policy's own steps, from the home pose toward the feeder
        seen.append(obs)
        obs = env.step(model.predict(obs, deterministic=True)[0])[0]
    _same_actions(model, seen)
    assert not np.array_equal(seen[0]["wrist_rgb"], seen[-1]["wrist_rgb"])  # the wrist camera moved with the tool
    env.close()
