"""One episode of a policy, start to end: the loop every evaluation, recording and video runs.

Episode ``i`` of an evaluation uses the reset options of :func:`episode_options`: with
``start_layers`` "random" it starts on layer ``i mod (max + 1)``, so every layer is covered
evenly whatever the count.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import gymnasium as gym

from agents.inference import lean

__all__ = ["EpisodeResult", "episode_options", "run_episode"]


@dataclass
class EpisodeResult:
    """What one episode of one policy achieved (times in s, errors in m and rad)."""

    policy: str
    seed: int
    start_layers: int
    blocks_to_place: int
    blocks_placed: int
    success: bool
    collapsed: bool
    completes_tower: bool
    tower_stood: bool | None
    steps: int
    sim_time: float
    wall_time: float
    errors: list[dict[str, float]] = field(default_factory=list)
    #: Where the block the episode ended on was left, if it was not placed: its errors to the slot at the end
    #: (``xy``, ``z``, ``yaw``), its x-y error when it came up (``start_xy``) and whether it was still held.
    unplaced: dict[str, float | bool] | None = None


def episode_options(env: gym.Env, env_kwargs: dict, index: int) -> dict | None:
    """Reset options of episode ``index``: layers spread evenly when start_layers is random."""
    if env_kwargs.get("start_layers", "random") != "random":
        return None
    return {"start_layers": index % (env.unwrapped.max_start_layers + 1)}


def run_episode(policy, env: gym.Env, seed: int, options: dict | None, name: str = "",
                on_step: Callable[[int], None] | None = None) -> EpisodeResult:
    """Run one episode to its end.

    :param policy: has ``predict(observation, deterministic=True) -> (action, state)``
    :param seed: seed of ``env.reset``
    :param options: options of ``env.reset``
    :param name: the policy's name in the result
    :param on_step: called with the step's index after each step (a video renders there)
    """
    start = time.perf_counter()
    policy = lean(policy)  # an SB3 model's one-observation predict without its per-call overhead
    obs, info = env.reset(seed=seed, options=options)
    steps, start_xy = 0, float(info["block_xy_error"])
    while True:
        action, _ = policy.predict(obs, deterministic=True)
        placed_before = info["blocks_placed"]
        obs, _, terminated, truncated, info = env.step(action)
        if on_step is not None:
            on_step(steps)
        steps += 1
        if info["blocks_placed"] != placed_before:  # the next block came up
            start_xy = float(info["block_xy_error"])
        if terminated or truncated:
            break
    unplaced = None
    if info["blocks_placed"] < info["blocks_to_place"]:
        unplaced = {"xy": float(info["block_xy_error"]), "z": float(info["block_z_error"]),
                    "yaw": float(info["block_yaw_error"]), "start_xy": start_xy, "held": bool(info["block_held"])}
    return EpisodeResult(
        policy=name, seed=seed, start_layers=info["start_layers"], blocks_to_place=info["blocks_to_place"],
        blocks_placed=info["blocks_placed"], success=bool(info["is_success"]), collapsed=bool(info["collapsed"]),
        completes_tower=bool(info["completes_tower"]), tower_stood=info["tower_stood"], steps=steps,
        sim_time=float(info["sim_time"]),
        wall_time=time.perf_counter() - start, errors=list(info["placement_errors"]), unplaced=unplaced,
    )
