"""Episodes are bit-identical to the recorded ones: the scripted expert, the shipped models and random
actions, in both action modes, hashed step by step (observations, actions, rewards, flags, info).

The digests in ``tests/data/episode_digests.json`` were recorded from the code before the env was split
into controllers, a task and an observation builder (issue 17). A refactor must leave them unchanged;
a deliberate change of behaviour re-records them with ``python tests/test_refactor_invariance.py --record``
and says so in its commit. Only the info keys recorded then are hashed, so new keys may be added.
Re-recorded since: ``expert-joint-last-layer``, when the joint-mode expert learned to rise only as high as
the arm reaches over the top layers (before, it stopped there for good), ``model-joint-*``, when the
shipped joint-mode model was retrained from demonstrations of that expert, and ``model-cartesian-*``, when
the shipped cartesian clone was re-made in a clean clone (its demonstrations recorded afresh). All of them
on 2026-12-21: on the machine of that day (an AMD EPYC with AVX-512 VNNI and BF16) every digest, the random
ones too, differed from the fixture with the code of the last landed commit as well, so that machine's last
bits differ beyond numpy's kernels; there the code of the change gave the same 18 digests as that commit.

The last bits differ between some machines beyond numpy's kernels too (the cause is not pinned down), so the
fixture keeps one set of digests per kind of machine met (``digests``, ``digests_of_other_machines``), each
recorded from the code before a change on that machine. An episode must match one of them; ``--record``,
a deliberate change, writes only this machine's set (the others are then out of date).

The episodes are hashed in a child process whose numpy keeps to the x86-64-v3 (AVX2) kernels: on a CPU
with AVX-512 numpy dispatches its trigonometry to other kernels, whose last bits differ, and every
episode's digest with them (measured on an AMD EPYC with AVX-512: all 16 expert and model digests
changed, the random ones did not). Every x86-64 machine of the last decade runs the AVX2 kernels alike.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import struct
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import jenga_gym

ROOT = Path(__file__).resolve().parent.parent
FIXTURE = Path(__file__).resolve().parent / "data" / "episode_digests.json"
STEPS = 200
# numpy's dispatch targets above x86-64-v3, switched off in the hashing process (module docstring)
PINNED = {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR AVX512_SKX AVX512_CLX AVX512_CNL"}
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


def all_digests(info_keys: list[str] | None) -> tuple[dict[str, str], list[str] | None]:
    """Every case's digest, in this process (models only where SB3 is installed)."""
    try:
        import stable_baselines3  # noqa: F401
        kinds = {"expert", "model", "random"}
    except ImportError:
        kinds = {"expert", "random"}
    digests, keys = {}, info_keys
    for name in sorted(CASES):
        if CASES[name][0] in kinds:
            digests[name], keys = episode_digest(name, keys)
    return digests, keys


def pinned_digests(info_keys: list[str] | None) -> tuple[dict[str, str], list[str] | None]:
    """:func:`all_digests` in a child process with numpy's kernels pinned (module docstring), on x86-64."""
    if platform.machine().lower() not in ("x86_64", "amd64") or os.environ.get("NPY_DISABLE_CPU_FEATURES"):
        return all_digests(info_keys)
    out = subprocess.run([sys.executable, __file__, "--digests", json.dumps(info_keys)], capture_output=True,
                         text=True, env={**os.environ, **PINNED}, cwd=ROOT, timeout=600, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"hashing the episodes failed:\n{out.stderr[-3000:]}")
    result = json.loads(out.stdout.strip().splitlines()[-1])
    return result["digests"], result["info_keys"]


@pytest.fixture(scope="module")
def digests() -> dict[str, str]:
    return pinned_digests(_recorded()["info_keys"])[0]


@pytest.mark.parametrize("name", sorted(CASES))
def test_episode_is_bit_identical_to_the_recording(name, digests):
    if CASES[name][0] == "model":
        pytest.importorskip("stable_baselines3")
    recorded = _recorded()
    known = [recorded["digests"]] + [m["digests"] for m in recorded.get("digests_of_other_machines", [])]
    assert digests[name] in {d[name] for d in known}, f"{name}: the episode changed"


def record() -> None:
    """Write the fixture from the code as it is."""
    digests, keys = pinned_digests(None)
    for name, digest in digests.items():
        print(name, digest)
    FIXTURE.parent.mkdir(exist_ok=True)
    FIXTURE.write_text(json.dumps({"info_keys": keys, "digests": digests}, indent=1) + "\n")


if __name__ == "__main__":
    if sys.argv[1:] == ["--record"]:
        record()
    elif len(sys.argv) == 3 and sys.argv[1] == "--digests":  # the child process of pinned_digests
        found, used = all_digests(json.loads(sys.argv[2]))
        print(json.dumps({"digests": found, "info_keys": used}))
    else:
        sys.exit("usage: python tests/test_refactor_invariance.py --record")
