"""The core install alone (``pip install -e .``, no extras): the env, the expert and its evaluation work, and a
command that needs an extra says which one in one line.

Run with the Python of a virtual environment that has only the core, from the repository's root
(``.ci/run`` does)::

    python3 -m venv .venv-core && .venv-core/bin/pip install -e . && .venv-core/bin/python tests/check_core_install.py

It is a script, not a pytest module, because the test suite's own environment has every extra.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
HEAVY = ("torch", "stable_baselines3", "sb3_contrib", "minari", "ray", "rliable", "pandas", "imageio", "tensorboard")


def _run(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN / argv[0]), *argv[1:]], cwd=REPO, capture_output=True, text=True, timeout=300)


def _refused_with_one_line(result: subprocess.CompletedProcess, extra: str) -> None:
    # PyBullet's C module prints its build time on import: the one line that is not the command's.
    lines = [line for line in result.stderr.splitlines() if line.strip() and not line.startswith("pybullet build")]
    assert result.returncode == 1, (result.returncode, result.stderr)
    assert "Traceback" not in result.stderr, result.stderr
    assert len(lines) == 1 and f'pip install "jenga_gym[{extra}]"' in lines[0], result.stderr


def check_no_extra_is_importable() -> None:
    importable = [name for name in HEAVY if importlib.util.find_spec(name) is not None]
    assert not importable, f"the core install brought {importable}"


def check_the_expert_places_a_block() -> None:
    import gymnasium as gym

    import jenga_gym  # noqa: F401  (registers the environment)
    from agents.scripted import ScriptedExpert

    for mode in ("cartesian", "joint"):
        env = gym.make("JengaTower-v0", action_mode=mode, blocks_per_episode=1, start_layers=3)
        expert = ScriptedExpert.for_env(env)
        obs, info = env.reset(seed=0)
        terminated = truncated = False
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(expert.predict(obs)[0])
        env.close()
        assert info["is_success"], (mode, info)


def check_the_scripted_evaluation() -> None:
    with tempfile.TemporaryDirectory() as out:
        result = _run("jenga-evaluate", "--policy", "scripted", "--episodes", "2", "--output", out)
        assert result.returncode == 0, result.stderr
        summary = json.loads((Path(out) / "results.json").read_text())["summary"]
        assert summary["scripted"]["block_success"] == 1.0, summary


def check_the_report() -> None:
    result = _run("jenga-report")
    assert result.returncode == 0 and "unexplained" in result.stdout, result.stderr


def check_missing_extras_are_named() -> None:
    _refused_with_one_line(_run("jenga-evaluate", "--policy", "models/bc_sac_JengaTower-v0.zip", "--episodes", "1"),
                           "train")
    _refused_with_one_line(_run("jenga-train", "--algo", "sac", "-n", "10"), "train")
    with tempfile.TemporaryDirectory() as out:
        _refused_with_one_line(_run("jenga-demos", "--episodes", "1", "--output", f"{out}/demos"), "train")
        _refused_with_one_line(_run("jenga-sweep", "--algo", "sac", "--seeds", "0", "-f", f"{out}/sweep"), "ray")
    _refused_with_one_line(_run("jenga-evaluate", "--policy", "scripted", "--ray-address", "local"), "ray")
    with tempfile.TemporaryDirectory() as out:
        _refused_with_one_line(_run("jenga-expert", "--video", f"{out}/build.gif"), "video")


def main() -> int:
    checks = [check_no_extra_is_importable, check_the_expert_places_a_block, check_the_scripted_evaluation,
              check_the_report, check_missing_extras_are_named]
    for check in checks:
        check()
        print(f"ok  {check.__name__}", flush=True)
    print(f"core install: {len(checks)} checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
