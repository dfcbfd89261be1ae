"""Episodes are bit-identical to the recorded ones: the scripted expert, the shipped models and random
actions, in both action modes, hashed step by step (observations, actions, rewards, flags, info).

The digests in ``tests/data/episode_digests.json`` were recorded from the code before the env was split
into controllers, a task and an observation builder (issue 17). A refactor must leave them unchanged;
a deliberate change of behaviour re-records them with ``python tests/test_refactor_invariance.py --record``
and says so in its commit. Only the info keys recorded then are hashed, so new keys may be added.
Re-recorded since: ``expert-joint-last-layer``, when the joint-mode expert learned to rise only as high as
the arm reaches over the top layers (before, it stopped there for good), ``model-joint-*``, when the
shipped joint-mode model was retrained from demonstrations of that expert, and ``model-cartesian-*``, when
the shipped cartesian clone was re-made in a clean clone (its demonstrations recorded afresh).
"""

from __future__ import annotations

import hashlib
import json
import struct
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import jenga_gym

ROOT = Path(__file__).resolve().parent.parent
FIXTURE = Path(__file__).resolve().parent / "data" / "episode_digests.json"
STEPS = 200
MODELS = {"cartesian": ROOT / "models" / "bc_sac_JengaTower-v0.zip",
          "joint": ROOT / "models" / "bc_sac_joint_JengaTower-v0.zip"}
# name -> (policy, action mode, seed, env kwargs, steps): each mode's expert, model and random actions over
# a few seeds; a dense-reward held start of two blocks; the last layer, which completes the tower (the stand test).
CASES: dict[str, tuple[str, str, int, dict, int]] = {}
for _mode in ("cartesian", "joint"):
    for _seed in (0, 1, 2):
        CASES[f"expert-{_mode}-{_seed}"] = ("expert", _mode, _seed, {"start_layers": "random"}, STEPS)
        CASES[f"model-{_mode}-{_seed}"] = ("model", _mode, _seed, {"start_layers": "random"}, STEPS)
    CASES[f"random-{_mode}-0"] = ("random", _mode, 0, {"start_layers": "random"}, STEPS)
    CASES[f"expert-{_mode}-dense-held"] = ("expert", _mode, 3, {"reward_type": "dense", "start_held": 0.5,
                                                                "blocks_per_episode": 2}, STEPS)
    CASES[f"expert-{_mode}-last-layer"] = ("expert", _mode, 4, {"start_layers": 17, "blocks_per_episode": 3}, 400)


def _feed(h, value) -> None:
    """Hash ``value`` canonically: types, shapes and the exact bits of every number."""
    if isinstance(value, np.ndarray):
        h.update(f"a{value.dtype.str}{value.shape}".encode())
        h.update(np.ascontiguousarray(value).tobytes())
    elif isinstance(value, (bool, np.bool_)):
        h.update(b"T" if value else b"F")
    elif isinstance(value, (int, np.integer)):
        h.update(f"i{int(value)};".encode())
    elif isinstance(value, (float, np.floating)):
        h.update(b"f" + struct.pack("<d", float(value)))
    elif value is None:
        h.update(b"N")
    elif isinstance(value, dict):
        h.update(f"d{len(value)}".encode())
        for key in sorted(value):
            h.update(f"{key}=".encode())
            _feed(h, value[key])
    elif isinstance(value, (list, tuple)):
        h.update(f"l{len(value)}".encode())
        for item in value:
            _feed(h, item)
    else:
        raise TypeError(f"cannot hash {type(value).__name__}")


def _policy(kind: str, env: gym.Env):
    if kind == "expert":
        from agents.scripted import ScriptedExpert

        return ScriptedExpert.for_env(env)
    if kind == "model":
        from agents.policies import load_policy

        return load_policy(str(MODELS[env.unwrapped.action_mode]), env)
    return None


def episode_digest(name: str, info_keys: list[str] | None = None) -> tuple[str, list[str]]:
    """The digest of case ``name``, hashing ``info_keys`` of each info (default: all of them).

    :return: hex digest, the info keys hashed
    """
    kind, mode, seed, kwargs, steps = CASES[name]
    env = gym.make(jenga_gym.ENV_ID, action_mode=mode, **kwargs)
    try:
        env.action_space.seed(seed)
        policy = _policy(kind, env)
        h = hashlib.sha256()
        obs, info = env.reset(seed=seed)
        keys = sorted(info) if info_keys is None else info_keys
        missing = set(keys) - set(info)
        assert not missing, f"info lost keys {sorted(missing)}"
        _feed(h, obs)
        _feed(h, {k: info[k] for k in keys})
        for _ in range(steps):
            action = env.action_space.sample() if policy is None else policy.predict(obs, deterministic=True)[0]
            _feed(h, np.asarray(action))
            obs, reward, terminated, truncated, info = env.step(action)
            _feed(h, [obs, reward, terminated, truncated, {k: info[k] for k in keys}])
            if terminated or truncated:
                obs, info = env.reset()
                _feed(h, obs)
                _feed(h, {k: info[k] for k in keys})
        return h.hexdigest(), keys
    finally:
        env.close()


def _recorded() -> dict:
    return json.loads(FIXTURE.read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_episode_is_bit_identical_to_the_recording(name):
    if CASES[name][0] == "model":
        pytest.importorskip("stable_baselines3")
    recorded = _recorded()
    digest, _ = episode_digest(name, recorded["info_keys"])
    assert digest == recorded["digests"][name], f"{name}: the episode changed"


def record() -> None:
    """Write the fixture from the code as it is."""
    digests, keys = {}, None
    for name in sorted(CASES):
        digests[name], keys = episode_digest(name, keys)
        print(name, digests[name])
    FIXTURE.parent.mkdir(exist_ok=True)
    FIXTURE.write_text(json.dumps({"info_keys": keys, "digests": digests}, indent=1) + "\n")


if __name__ == "__main__":
    if sys.argv[1:] != ["--record"]:
        sys.exit("usage: python tests/test_refactor_invariance.py --record")
    record()
