"""Camera observations (``obs_mode``): spaces, determinism, the depth encoding and the camera parameters."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import jenga_gym  # noqa: F401
from agents.scripted import ScriptedExpert
from jenga_gym.envs.jenga_tower import OBS_MODES, obs_field
from jenga_gym.envs.observation import OBS_SIZE, PROPRIOCEPTION_SIZE
from jenga_gym.sim.camera import WRIST_CAMERA, CameraConfig, decode_depth

IMAGE_MODES = [mode for mode in OBS_MODES if mode != "state"]
BOTH = ["scene", "wrist"]


def _make(mode: str, **kwargs) -> gym.Env:
    return gym.make("JengaTower-v0", obs_mode=mode, cameras=BOTH, camera_renderer="tiny", **kwargs)


@pytest.mark.parametrize("mode", IMAGE_MODES)
def test_every_image_mode_passes_check_env_with_its_keys(mode):
    env = _make(mode)
    try:
        check_env(env.unwrapped, skip_render_check=True)
        obs, _ = env.reset(seed=0)
        rgb, depth = "rgb" in mode, mode in ("depth", "rgbd", "state+rgbd")
        expected = {"observation", "achieved_goal", "desired_goal"}
        expected |= {f"{c}_rgb" for c in BOTH} if rgb else set()
        expected |= {f"{c}_depth" for c in BOTH} if depth else set()
        assert set(obs) == expected == set(env.observation_space.spaces)
        assert obs["observation"].shape == ((OBS_SIZE,) if mode.startswith("state") else (PROPRIOCEPTION_SIZE,))
        for key in expected - {"observation", "achieved_goal", "desired_goal"}:
            assert obs[key].dtype == np.uint8 and obs[key].shape == (3 if key.endswith("rgb") else 1, 84, 84)
            assert obs[key].std() > 1.0, f"{key} is blank"
    finally:
        env.close()


@pytest.mark.parametrize("mode", ["rgbd", "state+rgbd"])
def test_the_same_seed_gives_the_same_images(mode):
    def run(seed: int) -> list[dict]:
        env = _make(mode, start_layers=3)
        try:
            obs, _ = env.reset(seed=seed)
            env.action_space.seed(seed)
            frames = [obs]
            for _ in range(5):
                obs, *_ = env.step(env.action_space.sample())
                frames.append(obs)
            return frames
        finally:
            env.close()

    first, again, other = run(4), run(4), run(5)
    for a, b in zip(first, again, strict=True):
        for key in a:
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert any(not np.array_equal(a["scene_rgb"], c["scene_rgb"]) for a, c in zip(first, other, strict=True))


def test_image_only_modes_keep_the_proprioception_of_the_state_vector():
    state, pixels = gym.make("JengaTower-v0", start_layers=2), _make("rgbd", start_layers=2)
    try:
        expert = ScriptedExpert.for_env(state)
        full, _ = state.reset(seed=3)
        proprio, _ = pixels.reset(seed=3)
        for _ in range(20):  # the expert reads the state env; both take its actions
            np.testing.assert_array_equal(proprio["observation"], full["observation"][:PROPRIOCEPTION_SIZE])
            np.testing.assert_array_equal(proprio["desired_goal"], full["desired_goal"])
            action = expert.predict(full)[0]
            full, *_ = state.step(action)
            proprio, *_ = pixels.step(action)
        # obs_field reads the proprioception in either vector.
        np.testing.assert_array_equal(obs_field(proprio["observation"], "tool_position"),
                                      obs_field(full["observation"], "tool_position"))
    finally:
        state.close()
        pixels.close()


@pytest.mark.parametrize("camera", BOTH)
def test_a_pixel_and_its_depth_give_the_point_in_the_world(camera):
    # The block's top-face centre, projected with the camera's parameters, lands on a pixel whose decoded
    # depth is that point's depth: the intrinsics, the extrinsics and the depth encoding agree with the render.
    env = _make("state+rgbd", start_layers=0)
    try:
        obs, _ = env.reset(seed=2)  # the arm at home: the feeder's block in both cameras' view
        params = env.unwrapped.sensor_params()[camera]
        config = next(c for c in env.unwrapped.cameras if c.name == camera)
        top = obs_field(obs["observation"], "block_position") + np.array([0.0, 0.0, 0.0075])
        in_camera = params["extrinsic_cv"] @ np.append(top, 1.0)
        u, v, _ = params["intrinsic_cv"] @ (in_camera[:3] / in_camera[2])
        assert 0 <= u < config.width and 0 <= v < config.height, (u, v)
        depth = decode_depth(obs[f"{camera}_depth"][0], config)
        near = depth[int(round(v)) - 1:int(round(v)) + 2, int(round(u)) - 1:int(round(u)) + 2]
        assert np.abs(near - in_camera[2]).min() < 2 * config.depth_step, (near, in_camera[2])
        # cam2world_gl is the inverse of the OpenCV extrinsic up to the axes' flip.
        eye = params["cam2world_gl"][:3, 3]
        np.testing.assert_allclose(params["extrinsic_cv"][:3, :3] @ eye + params["extrinsic_cv"][:3, 3], 0.0,
                                   atol=1e-9)
    finally:
        env.close()


def test_the_scene_cameras_depth_puts_the_table_at_z_0():
    # Every pixel back-projected with the intrinsics and extrinsics: the table's pixels fall on z = 0
    # (a wrong focal length, principal point or axis convention tilts or shifts that plane), nothing below it.
    env = _make("depth", start_layers=0)
    try:
        obs, _ = env.reset(seed=0)
        params, config = env.unwrapped.sensor_params()["scene"], env.unwrapped.cameras[0]
        depth = decode_depth(obs["scene_depth"][0], config).astype(np.float64)
        v, u = np.nonzero(obs["scene_depth"][0] < 255)  # not the background
        K = params["intrinsic_cv"]
        z = depth[v, u]
        points = np.stack([(u - K[0, 2]) / K[0, 0] * z, (v - K[1, 2]) / K[1, 1] * z, z, np.ones_like(z)])
        world = np.linalg.inv(params["extrinsic_cv"]) @ points
        assert world[2].min() > -3 * config.depth_step
        on_table = np.abs(world[2]) < 2 * config.depth_step
        assert on_table.mean() > 0.5, on_table.mean()  # most of the scene below the horizon is table
    finally:
        env.close()


def test_the_wrist_camera_follows_the_tool():
    env = _make("depth", start_layers=0)
    try:
        obs, _ = env.reset(seed=1)
        before = env.unwrapped.sensor_params()
        for _ in range(10):
            obs, *_ = env.step(np.array([1.0, 0.0, 0.0, 0.0, -1.0], np.float32))
        after = env.unwrapped.sensor_params()
        np.testing.assert_array_equal(before["scene"]["extrinsic_cv"], after["scene"]["extrinsic_cv"])
        moved = after["wrist"]["cam2world_gl"][:3, 3] - before["wrist"]["cam2world_gl"][:3, 3]
        assert moved[0] > 0.05  # the tool went +x
    finally:
        env.close()


def test_sb3_builds_a_cnn_per_image_key():
    from stable_baselines3 import SAC
    from stable_baselines3.common.torch_layers import NatureCNN

    env = gym.make("JengaTower-v0", obs_mode="rgbd", camera_renderer="tiny")
    try:
        model = SAC("MultiInputPolicy", env, buffer_size=10, device="cpu", seed=0)
        assert model.observation_space == env.observation_space  # channels first: no VecTransposeImage
        extractors = model.policy.actor.features_extractor.extractors
        assert isinstance(extractors["scene_rgb"], NatureCNN) and isinstance(extractors["scene_depth"], NatureCNN)
        obs, _ = env.reset(seed=0)
        assert env.action_space.contains(model.predict(obs, deterministic=True)[0])
    finally:
        env.close()


@pytest.mark.parametrize("kwargs, message", [
    ({"obs_mode": "pixels"},
     r"obs_mode must be one of \['state', 'rgb', 'depth', 'rgbd', 'state\+rgbd'\], got 'pixels'"),
    ({"obs_mode": "rgb", "cameras": ["top"]}, r"unknown camera 'top'; the presets are \['scene', 'wrist'\]"),
    ({"obs_mode": "rgb", "cameras": []}, "cameras must be a non-empty list"),
    ({"obs_mode": "rgb", "cameras": ["scene", "scene"]}, r"camera names must be distinct, got \['scene', 'scene'\]"),
    ({"obs_mode": "rgb", "cameras": [{"name": "wrist", "width": 4}]},
     r"camera 'wrist': width must be an int in \[8, 1024\] px, got 4"),
    ({"obs_mode": "rgb", "cameras": [{"name": "wrist", "zoom": 2}]}, "a camera has no field 'zoom'"),
    ({"obs_mode": "rgb", "camera_renderer": "vulkan"}, r"camera renderer must be one of \['auto', 'tiny', 'egl'\]"),
])
def test_bad_camera_arguments_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        gym.make("JengaTower-v0", **kwargs)


def test_a_camera_dict_goes_over_its_preset():
    env = gym.make("JengaTower-v0", obs_mode="rgb", cameras=[{"name": "wrist", "width": 64, "height": 48}],
                   camera_renderer="tiny")
    try:
        (camera,) = env.unwrapped.cameras
        assert (camera.width, camera.height, camera.mount, camera.near) == (64, 48, "tool", WRIST_CAMERA.near)
        obs, _ = env.reset(seed=0)
        assert obs["wrist_rgb"].shape == (3, 48, 64)
        K = env.unwrapped.sensor_params()["wrist"]["intrinsic_cv"]
        assert K[1, 1] == pytest.approx(24 / math.tan(WRIST_CAMERA.fov / 2)) and K[0, 2] == 31.5
    finally:
        env.close()


@pytest.mark.parametrize("fields, message", [
    ({"name": "my camera"}, "camera name must be an identifier"),
    ({"fov": math.pi}, r"fov must be an angle in \(0, pi\) rad"),
    ({"near": 0.5, "far": 0.4}, "near and far must satisfy 0 < near < far <= 20 m"),
    ({"mount": "arm"}, r"mount must be one of \['world', 'tool'\], got 'arm'"),
    ({"eye": (0.0, 0.0)}, "eye must be three finite numbers"),
    ({"up": (0.49, 0.52, 0.22)}, "up must not be along the line of sight"),
])
def test_bad_camera_configs_are_refused(fields, message):
    with pytest.raises(ValueError, match=message):
        CameraConfig(**fields)


def test_the_evaluation_runs_the_expert_beside_a_camera_policy_on_the_same_episodes():
    from agents.evaluate import evaluate

    pixels = {"obs_mode": "rgbd", "cameras": [{"name": "scene", "width": 16, "height": 16}],
              "camera_renderer": "tiny", "start_layers": 17}
    on_pixels = evaluate(["scripted", "random"], pixels, episodes=2, seed=7, progress=False)
    on_state = evaluate(["scripted"], {"start_layers": 17}, episodes=2, seed=7, progress=False)
    assert [r.success for r in on_pixels["scripted"]] == [r.success for r in on_state["scripted"]] == [True, True]
    assert [r.steps for r in on_pixels["scripted"]] == [r.steps for r in on_state["scripted"]]
    assert len(on_pixels["random"]) == 2
