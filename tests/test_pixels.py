"""The camera policy's feature map (agents.pixels) and the auxiliary head's part in behaviour cloning."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3 import SAC

import jenga_gym  # noqa: F401  (registers the env)
from agents.cloning import BehaviourCloning, auxiliary_labels, clone_actions, demo_labels
from agents.dataset import fit_observations, to_transitions
from agents.pixels import AUXILIARY_SIZE, PixelFeatures, _random_shift, auxiliary_targets
from agents.recording import record_demos
from jenga_gym.envs.jenga_tower import OBSERVATION_SLICES

CAMERAS = [{"name": "scene", "width": 40, "height": 40}, {"name": "wrist", "width": 40, "height": 40}]
ENV_KW = {"blocks_per_episode": 1, "start_layers": 3, "cameras": CAMERAS, "camera_renderer": "tiny"}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """Two expert episodes with the state and the images, and an image-only SAC over the same cameras."""
    path = tmp_path_factory.mktemp("pixels") / "demos"
    record_demos(2, {**ENV_KW, "obs_mode": "state+rgbd"}, only_success=False, path_or_id=str(path), seed=0,
                 progress=False)
    from agents.dataset import load_demos

    env = gym.make("JengaTower-v0", obs_mode="rgbd", **ENV_KW)
    model = SAC("MultiInputPolicy", env, buffer_size=10, seed=0,
                policy_kwargs={"net_arch": [32], "features_extractor_class": PixelFeatures})
    yield load_demos(str(path)), model
    env.close()


def test_auxiliary_targets_scale_the_block_fields_of_the_state():
    state = np.zeros(OBSERVATION_SLICES["tower_top"].stop, dtype=np.float32)
    state[OBSERVATION_SLICES["block_minus_tool"]] = (0.01, -0.02, 0.0)
    state[OBSERVATION_SLICES["block_position"]] = (-0.25, 0.25, 0.0075)
    state[OBSERVATION_SLICES["block_up_z"]] = 1.0
    targets = auxiliary_targets(state)
    assert targets.shape == (AUXILIARY_SIZE,) and targets.dtype == np.float32
    np.testing.assert_allclose(targets[:3], np.tanh([0.5, -1.0, 0.0]), rtol=1e-6)
    np.testing.assert_allclose(targets[5:8], [-0.25 / 0.3, 0.25 / 0.3, 0.0075 / 0.3], rtol=1e-6)
    assert targets[10] == 1.0  # block_up_z
    with pytest.raises(ValueError, match="need the full state observation .*got 27 values"):
        auxiliary_targets(state[:27])


def test_the_features_read_images_proprioception_and_goal_not_the_block(recorded):
    _, model = recorded
    actor = model.policy.actor
    extractor = actor.features_extractor
    extractor.eval()

    def features(obs):
        with th.no_grad():  # as the actor calls it: SB3 scales the uint8 images to [0, 1] first
            return actor.extract_features(model.policy.obs_to_tensor(obs)[0], extractor)

    obs = model.observation_space.sample()
    seen = features(obs)
    assert seen.shape == (1, extractor.features_dim)
    assert th.equal(features(obs), seen)  # no augmentation outside training
    assert th.equal(features({**obs, "achieved_goal": obs["achieved_goal"] + 1.0}), seen)  # not the block's pose
    for key in ("scene_rgb", "wrist_depth", "desired_goal", "observation"):
        changed = 255 - obs[key] if obs[key].dtype == np.uint8 else obs[key] + 0.5
        assert not th.equal(features({**obs, key: changed}), seen), key


def test_the_random_shift_moves_each_image_by_at_most_its_bound():
    th.manual_seed(0)
    image = th.zeros(8, 1, 20, 20)
    image[:, :, 10, 10] = 1.0
    shifted = _random_shift(image, 2)
    assert shifted.shape == image.shape
    for one in shifted:
        (row, col), = th.nonzero(one[0] == 1.0).tolist()
        assert abs(row - 10) <= 2 and abs(col - 10) <= 2
    assert len({tuple(th.nonzero(one[0] == 1.0)[0].tolist()) for one in shifted}) > 1


def test_the_feature_map_refuses_observations_it_cannot_read():
    state_env = gym.make("JengaTower-v0", obs_mode="state+rgbd", **ENV_KW)
    rgb_env = gym.make("JengaTower-v0", obs_mode="rgb", **ENV_KW)
    with pytest.raises(ValueError, match="proprioception"):
        PixelFeatures(state_env.observation_space)
    with pytest.raises(ValueError, match="shift must be an integer number of pixels in \\[0, 8\\], got 9"):
        PixelFeatures(rgb_env.observation_space, shift=9)
    with pytest.raises(ValueError, match="auxiliary_weight must be a number in \\[0, 100\\], got -1"):
        PixelFeatures(rgb_env.observation_space, auxiliary_weight=-1)
    no_camera_env = gym.make("JengaTower-v0")
    with pytest.raises(ValueError, match="needs camera images"):
        PixelFeatures(no_camera_env.observation_space)
    for env in (state_env, rgb_env, no_camera_env):
        env.close()


def test_cloning_fits_the_auxiliary_head_to_the_recorded_state(recorded):
    episodes, model = recorded
    labels = auxiliary_labels(model, episodes)
    steps = sum(len(ep) for ep in episodes)
    assert labels.shape == (steps, AUXILIARY_SIZE)
    first = episodes[0].observations["observation"][0]
    np.testing.assert_allclose(labels[0], auxiliary_targets(first))
    # Cut to what the policy sees; the head learns the block's place from the images.
    data = to_transitions(fit_observations(episodes, model.observation_space))
    actions = demo_labels(data)
    cloning = BehaviourCloning(model, data["observation"], actions, auxiliary=labels)
    idx = np.arange(len(cloning))

    def auxiliary_error():
        model.policy.set_training_mode(False)
        with th.no_grad():
            cloning.loss(idx)
            estimate = model.policy.actor.features_extractor.last_auxiliary.numpy()
        return float(np.mean((estimate - labels) ** 2))

    before = auxiliary_error()
    extractor = model.policy.actor.features_extractor
    with th.no_grad():  # the head's weight scales its loss, and only its loss
        model.policy.set_training_mode(False)
        once, action_loss = cloning.loss(idx)
        extractor.auxiliary_weight = 3.0
        thrice, same_action_loss = cloning.loss(idx)
        extractor.auxiliary_weight = 1.0
    assert same_action_loss == action_loss
    assert float(thrice - once) == pytest.approx(2 * before, rel=1e-4)
    clone_actions(model, data["observation"], actions, epochs=30, batch_size=64, auxiliary=labels)
    assert auxiliary_error() < 0.5 * before
    # Targets that do not fit, or an extractor without a head, are refused.
    with pytest.raises(ValueError, match=f"do not fit {steps} actions and the head's {AUXILIARY_SIZE} outputs"):
        BehaviourCloning(model, data["observation"], actions, auxiliary=labels[:, :3])
    plain = SAC("MultiInputPolicy", model.get_env(), buffer_size=10, policy_kwargs={"net_arch": [8]})
    assert auxiliary_labels(plain, episodes) is None
    with pytest.raises(TypeError, match="auxiliary head, the actor's is CombinedExtractor"):
        BehaviourCloning(plain, data["observation"], actions, auxiliary=labels)


def test_a_camera_policy_acts_on_its_part_of_an_observation_with_the_state(recorded, tmp_path):
    from agents.policies import CutObservationPolicy, load_policy
    from jenga_gym.envs.observation import PROPRIOCEPTION_SIZE

    episodes, model = recorded
    model.save(tmp_path / "camera.zip")
    env = gym.make("JengaTower-v0", obs_mode="state+rgbd", **ENV_KW)
    state_only = gym.make("JengaTower-v0", **ENV_KW)
    try:
        policy = load_policy(str(tmp_path / "camera.zip"), env)
        assert isinstance(policy, CutObservationPolicy)
        obs, _ = env.reset(seed=5)
        for _ in range(3):
            seen = {k: obs[k] for k in model.observation_space.spaces}
            seen["observation"] = obs["observation"][:PROPRIOCEPTION_SIZE]
            action = policy.predict(obs)[0]
            np.testing.assert_array_equal(action, policy.model.predict(seen, deterministic=True)[0])
            obs = env.step(action)[0]
        # An environment without the images is refused as before.
        with pytest.raises(ValueError, match="was trained on observation Dict"):
            load_policy(str(tmp_path / "camera.zip"), state_only)
    finally:
        env.close()
        state_only.close()


def test_a_dagger_round_of_a_camera_policy_labels_from_the_state_and_fits_the_head(recorded, tmp_path,
                                                                                 monkeypatch):
    import agents.cloning
    from agents.dagger import DaggerSettings, dagger_round, labelled_env_kwargs
    from agents.dataset import load_demos
    from jenga_gym.envs.observation import OBS_SIZE, PROPRIOCEPTION_SIZE

    episodes, model = recorded
    assert labelled_env_kwargs({"obs_mode": "rgbd"}, {"blocks_per_episode": 3}) == {
        "obs_mode": "state+rgbd", "blocks_per_episode": 3}
    assert labelled_env_kwargs({"obs_mode": "state"}, {}) == {"obs_mode": "state"}
    seen = {}
    real_clone = agents.cloning.clone_actions

    def clone_and_keep(model, observations, actions, **kwargs):
        seen.update(observation=observations["observation"].shape, auxiliary=kwargs["auxiliary"])
        return real_clone(model, observations, actions, **kwargs)

    monkeypatch.setattr(agents.cloning, "clone_actions", clone_and_keep)
    pool = list(episodes)
    settings = DaggerSettings(rounds=1, episodes=1, epochs=1, env_kwargs={"blocks_per_episode": 1})
    record = dagger_round(model, pool, settings, 0, tmp_path, {**ENV_KW, "obs_mode": "rgbd"}, 0, progress=False)
    (new,) = load_demos(str(tmp_path / "dagger" / "round_0"))
    assert new.observations["observation"].shape[-1] == OBS_SIZE  # the state, for the expert's labels
    assert "scene_rgb" in new.observations and len(pool) == len(episodes) + 1
    steps = sum(len(ep) for ep in pool)
    assert record["pool_transitions"] == steps and seen["observation"] == (steps, PROPRIOCEPTION_SIZE)
    np.testing.assert_allclose(seen["auxiliary"], auxiliary_labels(model, pool))
    assert seen["auxiliary"].shape == (steps, AUXILIARY_SIZE)


def test_the_logistic_suction_loss_moves_a_policy_that_holds_on_where_it_should_let_go(recorded):
    # Labels of exactly +-1 fitted by MSE on tanh(mean) drive the mean where tanh is flat: a release label
    # then barely pulls on a policy that holds on. The cross-entropy on the logit 2 mean pulls with its error.
    import torch.nn.functional as F

    episodes, model = recorded
    data = to_transitions(fit_observations(episodes, model.observation_space))
    actions = demo_labels(data).copy()
    actions[:, -1] = -1.0  # let go everywhere
    idx = np.arange(len(actions))
    actor = model.policy.actor
    with th.no_grad():
        actor.mu.bias[-1] = 6.0  # ... where the policy holds on, saturated
    grads = {}
    for loss_name in ("mse", "logistic"):
        cloning = BehaviourCloning(model, data["observation"], actions, suction_loss=loss_name)
        actor.zero_grad()
        total, action_mse = cloning.loss(idx)
        total.backward()
        grads[loss_name] = float(actor.mu.bias.grad[-1])
    assert grads["logistic"] > 1000 * grads["mse"] > 0  # both toward letting go; the MSE's all but nothing
    with th.no_grad():  # the loss fitted: the motion's MSE and the suction's cross-entropy, in its share
        model.policy.set_training_mode(False)
        total, action_mse = cloning.loss(idx)
        mean, log_std, _ = actor.get_action_dist_params(model.policy.obs_to_tensor(data["observation"])[0])
        target = th.as_tensor(model.policy.scale_action(actions), dtype=th.float32)
        expected = (F.mse_loss(th.tanh(mean[:, :-1]), target[:, :-1]) * 4 / 5
                    + F.binary_cross_entropy_with_logits(2 * mean[:, -1], th.zeros(len(idx))) / 5
                    + 0.1 * F.mse_loss(log_std, th.full_like(log_std, np.log(0.1))))
        assert float(total) == pytest.approx(float(expected), rel=1e-5)
        assert float(action_mse) == pytest.approx(float(F.mse_loss(th.tanh(mean), target)), rel=1e-5)
    with pytest.raises(ValueError, match=r"suction_loss must be one of \['mse', 'logistic'\], got 'hinge'"):
        BehaviourCloning(model, data["observation"], actions, suction_loss="hinge")
    with pytest.raises(ValueError, match="suction_loss 'logistic' fits the pre-tanh mean of a stochastic actor"):
        BehaviourCloning(model, data["observation"], actions, exploration_std=None, suction_loss="logistic")
