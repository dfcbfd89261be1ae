"""One episode of a policy rendered to a GIF or MP4: used by ``python -m agents.evaluate --video``
and by the expert's ``python -m agents.scripted``.

It takes a ready policy (anything with Stable-Baselines3's ``predict``) and the environment
the caller made for it with :func:`make_video_env`, so it imports no policy: the evaluation
and the expert both import it, and it imports neither of them (only the episode loop of
:mod:`agents.rollout`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym

from agents.rollout import EpisodeResult, run_episode
from jenga_gym import ENV_ID
from jenga_gym.extras import require
from jenga_gym.validation import is_int_in

__all__ = ["VIDEO_SUFFIXES", "RecordedEpisode", "check_video_path", "make_video_env", "record_video"]

VIDEO_SUFFIXES = (".gif", ".mp4")


@dataclass
class RecordedEpisode:
    """What a recorded episode did.

    :param episode: the episode's result (its wall time includes the rendering)
    :param frames: frames written to the video
    """

    episode: EpisodeResult
    frames: int


def check_video_path(path: str | Path) -> Path:
    """``path`` as a Path, or ``ValueError`` unless it ends in .gif or .mp4, or :class:`jenga_gym.extras.MissingExtra`
    without the ``video`` extra (checked before any episode runs)."""
    path = Path(path)
    if path.suffix.lower() not in VIDEO_SUFFIXES:
        raise ValueError(f"video path must end in .gif or .mp4, got {str(path)!r}")
    require("video", "writing a video")
    return path


def make_video_env(env_kwargs: dict | None = None, size: int = 320, env_id: str = ENV_ID) -> gym.Env:
    """The environment ``env_id`` with ``env_kwargs``, rendering ``size`` x ``size`` RGB frames.

    :raises ValueError: bad environment arguments (the environment's own message)
    """
    if not is_int_in(size, 16, 4096):
        raise ValueError(f"video size must be an int in [16, 4096] pixels, got {size!r}")
    kwargs = dict(env_kwargs or {}, render_mode="rgb_array", render_size=(size, size))
    return gym.make(env_id, **kwargs)


def record_video(policy, env: gym.Env, path: str | Path, seed: int, options: dict | None = None, fps: int = 12,
                 frame_every: int | None = None, final_frame: str | Path | None = None,
                 name: str = "") -> RecordedEpisode:
    """Run one episode of ``policy`` on ``env`` and write every ``frame_every``-th step, and the last
    one, to ``path`` (GIF or MP4); the last frame also to ``final_frame`` (PNG) if given.

    :param policy: has ``predict(observation, deterministic=True) -> (action, state)``
    :param env: made with :func:`make_video_env` (``render_mode="rgb_array"``); not closed here
    :param seed: seed of ``env.reset``
    :param options: options of ``env.reset``
    :param fps: frames per second of the video
    :param frame_every: keep every N-th step; default real time at ``fps``
    :param name: the policy's name in the result
    """
    path = check_video_path(path)
    import imageio.v2 as imageio  # the video extra, checked by check_video_path

    if fps < 1 or (frame_every is not None and frame_every < 1):
        raise ValueError(f"fps and frame_every must be >= 1, got fps={fps}, frame_every={frame_every}")
    if env.render_mode != "rgb_array":
        raise ValueError(f"record_video needs an environment with render_mode='rgb_array', got {env.render_mode!r}")
    every = frame_every or max(1, round(env.metadata["render_fps"] / fps))
    frames: list = []

    def render(step: int) -> None:
        if step % every == 0:
            frames.append(env.render())

    episode = run_episode(policy, env, seed, options, name=name, on_step=render)
    frames.append(env.render())
    if final_frame:
        Path(final_frame).parent.mkdir(parents=True, exist_ok=True)
        imageio.imwrite(final_frame, frames[-1])
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".gif":
        imageio.mimsave(path, frames, duration=1000 / fps, loop=0)
    else:
        imageio.mimsave(path, frames, fps=fps, macro_block_size=1)
    return RecordedEpisode(episode=episode, frames=len(frames))
