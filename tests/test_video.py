"""Recording an episode to a GIF or MP4 (agents/video.py), and the evaluation's ``--video``."""

from __future__ import annotations

import math

import pytest

from agents.policies import RandomPolicy
from agents.scripted import ScriptedExpert
from agents.video import check_video_path, make_video_env, record_video

TOP_LAYER = 17  # the shortest episodes: the block goes on the last layer


@pytest.fixture
def env():
    env = make_video_env({"start_layers": TOP_LAYER}, size=64)
    yield env
    env.close()


def test_record_video_gif_and_final_frame(env, tmp_path):
    from PIL import Image

    gif, last = tmp_path / "videos" / "episode.gif", tmp_path / "frames" / "last.png"
    recorded = record_video(ScriptedExpert.for_env(env), env, gif, seed=0, final_frame=last)
    assert recorded.episode.success and recorded.episode.start_layers == TOP_LAYER
    # Real time at 12 fps from 24 Hz: every 2nd step, and the last frame.
    assert recorded.frames == math.ceil(recorded.episode.steps / 2) + 1 and recorded.frames > 10
    assert recorded.episode.wall_time > 0
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    with Image.open(gif) as image:
        assert image.size == (64, 64)
        assert 1 < image.n_frames <= recorded.frames  # identical consecutive frames may be merged
    with Image.open(last) as image:
        assert image.format == "PNG" and image.size == (64, 64)


def test_record_video_mp4_with_a_stride(tmp_path):
    mp4 = tmp_path / "episode.mp4"
    env = make_video_env({"start_layers": TOP_LAYER, "steps_per_block": 30}, size=64)  # random: truncated
    try:
        recorded = record_video(RandomPolicy(env.action_space, seed=0), env, mp4, seed=1, fps=8, frame_every=7)
    finally:
        env.close()
    assert recorded.episode.steps == 30 and not recorded.episode.success
    assert recorded.frames == math.ceil(30 / 7) + 1
    assert mp4.stat().st_size > 0 and b"ftyp" in mp4.read_bytes()[:64]


def test_record_video_refuses_bad_arguments(env, tmp_path):
    expert = ScriptedExpert.for_env(env)
    with pytest.raises(ValueError, match=r"\.gif or \.mp4, got '.*x\.avi'"):
        record_video(expert, env, tmp_path / "x.avi", seed=0)
    with pytest.raises(ValueError, match="fps and frame_every must be >= 1"):
        record_video(expert, env, tmp_path / "x.gif", seed=0, frame_every=0)
    assert not list(tmp_path.iterdir())
    with pytest.raises(ValueError, match="video path must end in"):
        check_video_path("clip.webm")
    assert check_video_path("clip.MP4").suffix == ".MP4"


def test_record_video_needs_an_rgb_array_env(tmp_path):
    import gymnasium as gym

    from jenga_gym import ENV_ID

    plain = gym.make(ENV_ID)
    try:
        with pytest.raises(ValueError, match="render_mode='rgb_array'"):
            record_video(ScriptedExpert.for_env(plain), plain, tmp_path / "x.gif", seed=0)
    finally:
        plain.close()


@pytest.mark.parametrize("size", [8, 5000, 64.0, True])
def test_make_video_env_refuses_bad_sizes(size):
    with pytest.raises(ValueError, match=r"video size must be an int in \[16, 4096\]"):
        make_video_env({}, size=size)


def test_evaluate_cli_records_the_first_policy(tmp_path, capsys):
    from agents.evaluate import main

    gif = tmp_path / "eval.gif"
    main(["--policy", "scripted", "--episodes", "1", "--env-kwargs", f"start_layers:{TOP_LAYER}",
          "--video", str(gif), "--frame-every", "30", "--no-progress"])
    out = capsys.readouterr().out
    assert f"wrote {gif}" in out and gif.read_bytes()[:3] == b"GIF"
