"""The fixed feature map of the learned policies (agents.features)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch

from agents.features import COARSE_SCALES, FINE_SCALES, JengaFeatures
from jenga_gym import ENV_ID
from jenga_gym.envs.jenga_tower import OBSERVATION_LAYOUT, OBSERVATION_SLICES

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def env():
    env = gym.make(ENV_ID)
    yield env
    env.close()


def _features(extractor: JengaFeatures, obs: dict) -> np.ndarray:
    with torch.no_grad():
        return extractor({k: torch.as_tensor(np.asarray(v, dtype=np.float32))[None] for k, v in obs.items()})[0].numpy()


def _slice(name: str) -> slice:
    return OBSERVATION_SLICES[name]


def test_every_field_has_a_scale_and_the_features_are_bounded(env):
    assert set(COARSE_SCALES) == {name for name, _ in OBSERVATION_LAYOUT}
    extractor = JengaFeatures(env.observation_space)
    obs, _ = env.reset(seed=3, options={"start_layers": 17})  # the highest slot: the largest coordinates
    f = _features(extractor, obs)
    assert f.shape == (extractor.features_dim,) and np.isfinite(f).all()
    assert np.abs(f).max() < 3.0  # scaled to order one, unlike raw joint speeds or filled flags x 100


def test_fine_channels_resolve_millimetres(env):
    extractor = JengaFeatures(env.observation_space)
    obs, _ = env.reset(seed=0)
    n_obs = obs["observation"].size
    n_goal = obs["desired_goal"].size
    near = {k: v.copy() for k, v in obs.items()}
    near["observation"][_slice("slot_minus_block")] = [0.0, 0.0, 0.0]
    moved = {k: v.copy() for k, v in near.items()}
    moved["observation"][_slice("slot_minus_block")] = [0.001, 0.0, 0.0]  # 1 mm
    diff = _features(extractor, moved) - _features(extractor, near)
    coarse = diff[_slice("slot_minus_block")][0]
    fine_start = n_obs + 2 * n_goal  # the fine channels follow the scaled observation and goals
    finest = [i for i, (name, scale) in enumerate(FINE_SCALES) if name == "slot_minus_block" and scale == 0.002][0]
    fine = diff[fine_start + 3 * finest]
    assert coarse == pytest.approx(0.001 / 0.3, rel=1e-3)
    assert fine == pytest.approx(np.tanh(0.5), rel=1e-3)  # 150x the coarse input for the same millimetre
    # Far from the slot the fine channel saturates instead of growing without bound.
    far = {k: v.copy() for k, v in near.items()}
    far["observation"][_slice("slot_minus_block")] = [0.3, 0.0, 0.0]
    assert _features(extractor, far)[fine_start + 3 * finest] == pytest.approx(1.0, abs=1e-6)


def test_rejects_another_observation_space():
    space = gym.spaces.Dict({k: gym.spaces.Box(-1, 1, (n,)) for k, n in
                             (("observation", 10), ("achieved_goal", 3), ("desired_goal", 3))})
    with pytest.raises(ValueError, match="observation of size 73, got \\(10,\\)"):
        JengaFeatures(space)


def test_saved_model_needs_nothing_but_its_zip(env, tmp_path):
    from stable_baselines3 import SAC

    model = SAC("MultiInputPolicy", env, policy_kwargs={"features_extractor_class": JengaFeatures, "net_arch": [16]},
                buffer_size=10, device="cpu", seed=0)
    obs, _ = env.reset(seed=1)
    before, _ = model.predict(obs, deterministic=True)
    model.save(tmp_path / "m.zip")
    again = SAC.load(tmp_path / "m.zip", device="cpu", custom_objects={"buffer_size": 1})
    assert isinstance(again.actor.features_extractor, JengaFeatures)
    np.testing.assert_array_equal(again.predict(obs, deterministic=True)[0], before)


def _reference_features(extractor: JengaFeatures, obs: dict[str, torch.Tensor]) -> torch.Tensor:
    """The feature map written field by field, as it was defined before the one-pass forward."""
    o, achieved, desired = obs["observation"], obs["achieved_goal"], obs["desired_goal"]

    def f(name: str) -> torch.Tensor:
        return o[..., OBSERVATION_SLICES[name]]

    vectors = {
        "slot_minus_block": f("slot_minus_block"),
        "block_minus_tool": f("block_minus_tool"),
        "tool_lag": f("target_tool_position") - f("tool_position"),
        "goal_minus_achieved": desired[..., :3] - achieved[..., :3],
    }
    fine = [torch.tanh(vectors[name] / scale) for name, scale in FINE_SCALES]

    def sin_diff(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        return a[..., 1:2] * b[..., 0:1] - a[..., 0:1] * b[..., 1:2]

    headings = [sin_diff(f("slot_yaw_cos_sin_2"), f("block_yaw_cos_sin_2")),
                sin_diff(desired[..., 3:5], achieved[..., 3:5]),
                sin_diff(f("target_tool_yaw_cos_sin"), f("tool_yaw_cos_sin"))]
    return torch.cat([o / extractor.obs_scale, achieved / extractor.goal_scale, desired / extractor.goal_scale,
                      *fine, *headings], dim=-1)


def test_one_pass_forward_equals_the_field_by_field_definition(env):
    """Real observations of random and expert steps, plus wide random values: the same bits."""
    from agents.scripted import ScriptedExpert

    extractor = JengaFeatures(env.observation_space)
    expert = ScriptedExpert("cartesian")
    rows: dict[str, list[np.ndarray]] = {k: [] for k in env.observation_space.spaces}
    env.action_space.seed(0)
    for seed in range(4):
        obs, _ = env.reset(seed=seed)
        for _ in range(60):
            action = expert.predict(obs)[0] if seed % 2 else env.action_space.sample()
            obs, _, terminated, truncated, _ = env.step(action)
            for k in rows:
                rows[k].append(obs[k])
            if terminated or truncated:
                break
    batch = {k: torch.as_tensor(np.array(v)) for k, v in rows.items()}
    rng = np.random.default_rng(0)
    wide = {k: torch.as_tensor(rng.normal(scale=0.5, size=(64, *space.shape)).astype(np.float32))
            for k, space in env.observation_space.spaces.items()}
    with torch.no_grad():
        for obs in (batch, wide):
            assert torch.equal(extractor(obs), _reference_features(extractor, obs))


def test_saved_state_holds_only_the_two_scales(env):
    """The one-pass forward's constants are not saved: the shipped model zips load unchanged."""
    assert set(JengaFeatures(env.observation_space).state_dict()) == {"obs_scale", "goal_scale"}
