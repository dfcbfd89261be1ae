"""train.py with a ``residual`` entry: PPO on a frozen base (hyperparams/ppo_residual.yml), tiny runs."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml

torch.set_num_threads(1)

import jenga_gym  # noqa: E402,F401
from agents.policies import load_model, load_policy  # noqa: E402
from agents.residual import ResidualPolicy, ResidualSettings  # noqa: E402
from agents.runs import read_evaluations  # noqa: E402
from agents.training import train_from_argv  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
ENV = "JengaTower-v0"
BASE = REPO / "models" / "bc_sac_JengaTower-v0.zip"


def _tiny(tmp_path: Path, **residual) -> Path:
    """The shipped entry shrunk: 3-block episodes of 40 steps a block, cut into per-block episodes (so every
    wrapper of the recipe runs), tiny networks and updates; its evaluations dropped (the periodic one is the
    tests' own: one episode)."""
    hp = yaml.safe_load((REPO / "hyperparams" / "ppo_residual.yml").read_text())[ENV]
    hp["env_kwargs"] = {**hp["env_kwargs"], "blocks_per_episode": 3, "steps_per_block": 40}
    hp["policy_kwargs"] = {**hp["policy_kwargs"], "net_arch": [32, 32]}
    hp["residual"] = {**hp["residual"], "base": str(BASE), "block_episodes": True, **residual}
    hp.pop("chain_eval")
    hp.update(n_steps=64, batch_size=32, n_epochs=2, eval_episodes=1)
    path = tmp_path / "ppo_residual.yml"
    path.write_text(yaml.safe_dump({ENV: hp}))
    return path


def _train(conf: Path, log: Path, n: int, *extra: str) -> Path:
    return train_from_argv(["--algo", "ppo", "-n", str(n), "-conf", str(conf), "-f", str(log), "--eval-freq", "64",
                            "--save-freq", "0", "--final-eval-episodes", "0", "--no-progress", *extra])


def test_a_held_residual_run_saves_its_base_as_the_policy(tmp_path):
    run = _train(_tiny(tmp_path, hold_steps=10_000), tmp_path / "logs", 128)
    assert (run / "residual_base.zip").read_bytes() == BASE.read_bytes()  # the run keeps its base
    env = gym.make(ENV, blocks_per_episode=1)
    policy = load_policy(str(run / f"{ENV}.zip"), env)
    assert isinstance(policy, ResidualPolicy)
    base = load_model(BASE)
    obs, _ = env.reset(seed=3)
    for _ in range(30):  # held all the run: the combined policy is its base, exactly
        action, _ = policy.predict(obs)
        np.testing.assert_array_equal(action, base.predict(obs, deterministic=True)[0])
        obs, *_ = env.step(action)
    # the periodic evaluation acted with the combined policy (the residual's own 4 numbers are no env action)
    steps, success = read_evaluations(run)
    assert list(steps) == [0, 64, 128] and np.shape(success) == (3, 1)


def test_an_unheld_residual_learns_and_resumes(tmp_path):
    conf, log = _tiny(tmp_path, hold_steps=0), tmp_path / "logs"
    run = _train(conf, log, 128)
    model = load_model(run / f"{ENV}.zip")
    assert float(model.policy.action_net.weight.detach().abs().sum()) > 0.0  # the residual moved off zero
    assert model.residual_settings == {"base": "residual_base.zip", "scale": 1.0, "gate": "speed_away_from_tower",
                                       "turn": True}
    resumed = _train(conf, log, 256, "--resume", str(run))
    assert resumed == run and load_model(run / f"{ENV}.zip").num_timesteps == 256
    assert load_model(run / f"{ENV}.zip").residual_settings == model.residual_settings


@pytest.mark.parametrize("entry, message", [
    ({"gate": "sideways"}, "gate must be one of"),
    ({"scale": 3.0}, "scale must be in (0, 2]"),
    ({"speed": 1}, "residual has unknown keys ['speed']"),
    ({"hold_steps": -1}, "residual.hold_steps must be an int in [0, 1000000000], got -1"),
    ({"turn": "yes"}, "residual.turn must be true, false or 'holding', got 'yes'"),
])
def test_bad_residual_settings_are_refused(entry, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        _train(_tiny(tmp_path, **entry), tmp_path / "logs", 64)
    assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not list((tmp_path / "logs").glob("*/*_*"))


def test_a_residual_is_trained_by_ppo_only(tmp_path, capsys):
    conf = _tiny(tmp_path)
    with pytest.raises(SystemExit) as exc:
        train_from_argv(["--algo", "sac", "-conf", str(conf), "-f", str(tmp_path / "logs"), "-n", "64"])
    assert exc.value.code == 2 and "a residual entry trains PPO on a frozen base" in capsys.readouterr().err


def test_a_missing_base_is_named(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        _train(_tiny(tmp_path, base="models/nowhere.zip"), tmp_path / "logs", 64)
    assert exc.value.code == 2 and "residual.base 'models/nowhere.zip': no such model" in capsys.readouterr().err
    assert not list((tmp_path / "logs").glob("*/*_*"))
    assert ResidualSettings.from_yaml(None) is None  # no entry: a policy of its own
