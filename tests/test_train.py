"""Training (train.py / agents.training): tiny runs of every algorithm, resume, demos, Ctrl-C, bad arguments.

Every run is tiny: a few hundred steps, a 2000-transition buffer, [32, 32] networks and 40-step
episodes (``steps_per_block: 40``, so HER can sample after ``learning_starts: 50``).
"""

from __future__ import annotations

import json
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml

torch.set_num_threads(1)

import jenga_gym  # noqa: E402,F401
from agents.evaluate import evaluate  # noqa: E402
from agents.policies import load_model, load_policy  # noqa: E402
from agents.runs import (  # noqa: E402
    next_run_folder,
    portable_command,
    read_block_outcomes,
    read_evaluations,
    write_evaluations,
)
from agents.training import (  # noqa: E402
    DEFAULTS,
    OFF_POLICY,
    TrainConfig,
    build_parser,
    hyperparams_file,
    load_hyperparams,
    train_from_argv,
)

REPO = Path(__file__).resolve().parent.parent
ENV = "JengaTower-v0"
EPISODE_STEPS = 40
ALGOS = ("sac", "td3", "ddpg", "tqc", "ppo")


# What a shipped entry may carry that a tiny run must not inherit: the demonstrations (hundreds of expert
# episodes recorded first), what needs them, and every evaluation setting (a shipped sac.yml ends each run with
# 20 whole 54-block builds, 15-30 s each: that made this file take 18 minutes).
_COSTLY_SETTINGS = ("demos", "pretrain_epochs", "hold_actor_steps", "bc_steps", "chain_eval", "eval_episodes")


def _tiny_hyperparams(algo: str, **extra) -> dict:
    """The repository's entry for ``algo``, shrunk, without its demonstrations and evaluations."""
    hp = yaml.safe_load((REPO / "hyperparams" / f"{algo}.yml").read_text())[ENV]
    hp["env_kwargs"] = {**hp.get("env_kwargs", {}), "steps_per_block": EPISODE_STEPS}
    hp["policy_kwargs"] = {**hp.get("policy_kwargs", {}), "net_arch": [32, 32]}
    for key in _COSTLY_SETTINGS:
        hp.pop(key, None)
    if algo == "ppo":
        hp.update(n_steps=64, batch_size=32, n_epochs=2)
    else:
        hp.update(buffer_size=2000, learning_starts=50, batch_size=32)
    hp.update(extra)
    return hp


def _write_yaml(path: Path, hp: dict) -> Path:
    path.write_text(yaml.safe_dump({ENV: hp}))
    return path


@pytest.fixture(scope="module")
def yamls(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("hyperparams")
    return {algo: _write_yaml(folder / f"{algo}.yml", _tiny_hyperparams(algo)) for algo in ALGOS}


def _args(algo: str, log: Path, conf: Path, n: int = 200, *extra: str) -> list[str]:
    return ["--algo", algo, "-n", str(n), "-conf", str(conf), "-f", str(log), "--eval-freq", "0",
            "--eval-episodes", "1", "--save-freq", "100", "--final-eval-episodes", "0", "--no-progress",
            "--env-kwargs", "start_layers:17", *extra]


def _progress(run: Path) -> int:
    return yaml.safe_load((run / "progress.yml").read_text())["num_timesteps"]


def _buffer_size(run: Path) -> int:
    from stable_baselines3.common.save_util import load_from_pkl

    return load_from_pkl(run / f"{ENV}_replay_buffer.pkl").size()


@pytest.fixture(scope="module")
def log_folder(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("logs")


@pytest.fixture(scope="module")
def trained(log_folder, yamls):
    """``trained(algo)``: the folder of one tiny run of ``algo`` in the module's log folder (PPO on one env)."""
    runs: dict[str, Path] = {}

    def get(algo: str) -> Path:
        if algo not in runs:
            extra = ("--n-envs", "1") if algo == "ppo" else ()
            runs[algo] = train_from_argv(_args(algo, log_folder, yamls[algo], 200, *extra))
        return runs[algo]

    return get


@pytest.mark.parametrize("algo", ALGOS)
def test_tiny_configs_build_no_tower_and_chain_nothing(algo, yamls, tmp_path):
    config = _config(*_args(algo, tmp_path, yamls[algo]))
    assert config.chain_eval.tower_every == 0 and config.chain_eval.episodes == 0
    assert config.eval_episodes == 1 and config.final_eval_episodes == 0 and config.demos is None
    shipped = yaml.safe_load((REPO / "hyperparams" / f"{algo}.yml").read_text())[ENV]
    assert not set(_COSTLY_SETTINGS) & set(yaml.safe_load(yamls[algo].read_text())[ENV]), shipped.keys()


# -- every algorithm ---------------------------------------------------------------------------------
@pytest.mark.parametrize("algo", ALGOS)
def test_smoke_run(algo, trained, log_folder):
    run = trained(algo)
    assert run == log_folder / algo / f"{ENV}_1"
    for name in (f"{ENV}.zip", "config.yml", "progress.yml", "timing.yml", "evaluations.npz", "best_model.zip",
                 "learning_curve.png"):
        assert (run / name).is_file(), name
    assert (run / "tb").is_dir() and any((run / "tb").rglob("events.out.tfevents.*"))
    assert (run / f"{ENV}_replay_buffer.pkl").is_file() == (algo in OFF_POLICY)
    assert not [p.name for p in run.iterdir() if p.name.startswith(".")]  # no temporary left behind
    assert not (run / "comparison").exists()  # --final-eval-episodes 0

    config = yaml.safe_load((run / "config.yml").read_text())
    assert config["algo"] == algo and config["env"] == ENV and config["n_timesteps"] == 200
    assert config["env_kwargs"]["start_layers"] == 17  # the command line over the YAML's "random"
    assert config["env_kwargs"]["steps_per_block"] == EPISODE_STEPS
    assert config["n_envs"] == 1 and config["seed"] == 0
    steps = _progress(run)
    assert 200 <= steps < 200 + 64 + 1  # PPO rounds up to whole rollouts of 64
    timing = yaml.safe_load((run / "timing.yml").read_text())
    assert timing["num_timesteps"] == steps
    curve = np.load(run / "evaluations.npz")
    assert curve["timesteps"].tolist() == [steps] and curve["successes"].shape == (1, 1)

    model_path = run / f"{ENV}.zip"
    env = gym.make(ENV, **config["env_kwargs"])
    try:
        policy = load_policy(str(model_path), env)  # the algorithm read from the file
        assert policy.num_timesteps == steps
        action, _ = policy.predict(env.reset(seed=0)[0], deterministic=True)
        assert np.shape(action) == (5,)
    finally:
        env.close()
    results = evaluate([str(model_path)], config["env_kwargs"], episodes=1, algo="ppo" if algo == "ppo" else None,
                       progress=False)
    (episode,) = results[str(model_path)]
    assert episode.start_layers == 17 and 1 <= episode.steps <= EPISODE_STEPS


def test_run_folders_increment(trained, log_folder, yamls):
    first = trained("sac")
    second = train_from_argv(_args("sac", log_folder, yamls["sac"], 200))
    assert (first.name, second.name) == (f"{ENV}_1", f"{ENV}_2")
    assert second.parent == first.parent == log_folder / "sac"
    assert (second / f"{ENV}.zip").is_file()


def _config(*argv: str) -> TrainConfig:
    return TrainConfig.from_args(build_parser().parse_args(list(argv)))


# -- the settings ----------------------------------------------------------------------------------
def test_settings_flags_over_the_yaml_over_the_defaults(tmp_path):
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", eval_episodes=2, n_envs=3, pretrain_epochs=5))
    yaml_entry = yaml.safe_load(conf.read_text())[ENV]
    from_yaml = _config("-conf", str(conf))
    assert (from_yaml.n_timesteps, from_yaml.n_envs, from_yaml.eval_episodes, from_yaml.pretrain_epochs) == (
        yaml_entry["n_timesteps"], 3, 2, 5)
    assert from_yaml.env_kwargs == yaml_entry["env_kwargs"] and from_yaml.hyperparams == yaml_entry
    flags = _config("-conf", str(conf), "-n", "7", "--n-envs", "1", "--eval-episodes", "1", "--pretrain-epochs", "0",
                    "--env-kwargs", "start_layers:3")
    assert (flags.n_timesteps, flags.n_envs, flags.eval_episodes, flags.pretrain_epochs) == (7, 1, 1, 0)
    assert flags.env_kwargs == {**yaml_entry["env_kwargs"], "start_layers": 3}
    bare_entry = {k: v for k, v in yaml_entry.items() if k not in ("n_timesteps", "n_envs", "eval_episodes",
                                                                   "pretrain_epochs")}
    bare = _config("-conf", str(_write_yaml(tmp_path / "bare.yml", bare_entry)))
    assert {k: getattr(bare, k) for k in DEFAULTS} == DEFAULTS
    with pytest.raises(AttributeError):  # frozen: a session's settings do not change under it
        flags.seed = 1


def test_settings_that_cannot_run_are_refused_before_a_run_folder(tmp_path, capsys):
    for algo, entry, message in (("sac", {"n_envs": 0}, "n_envs must be an int >= 1, got 0"),
                                 ("sac", {"bc_steps": 2}, "need demonstrations"),
                                 ("ppo", {"hold_actor_steps": 10, "demos": "x"}, "need an off-policy algorithm"),
                                 ("ppo", {"pretrain_epochs": 1, "demos": "x"}, "pretrain_epochs (behaviour cloning)")):
        conf = _write_yaml(tmp_path / f"{algo}.yml", _tiny_hyperparams(algo, **entry))
        with pytest.raises(SystemExit) as exc:
            train_from_argv(_args(algo, tmp_path / "logs", conf, 100))
        assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not list((tmp_path / "logs").glob("*/*_*"))


def test_hyperparams_lookup_order(tmp_path, monkeypatch):
    import agents
    from agents import training

    monkeypatch.chdir(tmp_path)
    # Outside a checkout's root: the checkout's hyperparams/ (this test runs from one).
    assert hyperparams_file("sac") == REPO / "hyperparams" / "sac.yml"
    assert load_hyperparams("sac", ENV) == yaml.safe_load((REPO / "hyperparams" / "sac.yml").read_text())[ENV]
    # ./hyperparams/ of the working directory first.
    (tmp_path / "hyperparams").mkdir()
    _write_yaml(tmp_path / "hyperparams" / "sac.yml", {"n_timesteps": 11})
    assert load_hyperparams("sac", ENV) == {"n_timesteps": 11}
    # An installed copy: neither of those, the YAMLs shipped as the package data agents.hyperparams.
    monkeypatch.chdir(tmp_path / "hyperparams")
    monkeypatch.setattr(training, "CHECKOUT_HYPERPARAMS", tmp_path / "not_a_checkout")
    site = tmp_path / "site" / "agents"
    (site / "hyperparams").mkdir(parents=True)
    _write_yaml(site / "hyperparams" / "sac.yml", {"n_timesteps": 22})
    monkeypatch.setattr(agents, "__path__", [str(site), *agents.__path__])
    sys.modules.pop("agents.hyperparams", None)
    try:
        assert load_hyperparams("sac", ENV) == {"n_timesteps": 22}
        with pytest.raises(FileNotFoundError, match=r"no hyperparameter file 'td3.yml' in .*give one with -conf"):
            load_hyperparams("td3", ENV)
    finally:
        sys.modules.pop("agents.hyperparams", None)
    # A given path is read as given, wherever it is.
    assert load_hyperparams("ppo", ENV, tmp_path / "hyperparams" / "sac.yml") == {"n_timesteps": 11}


def test_evaluations_file_round_trip_leaves_no_open_handle(tmp_path):
    import gc
    import warnings

    assert read_evaluations(tmp_path) == ([], [])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        write_evaluations(tmp_path, [0, 500], [[0.0, 1.0], [1.0, 1.0]])
        assert read_evaluations(tmp_path) == ([0, 500], [[0.0, 1.0], [1.0, 1.0]])
        gc.collect()
    assert not [w for w in caught if issubclass(w.category, ResourceWarning)]
    assert [p.name for p in tmp_path.iterdir()] == ["evaluations.npz"]  # the temporary was renamed over it


def test_run_records_name_no_folder_of_this_machine(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = portable_command([str(tmp_path / ".venv" / "bin" / "python"), str(tmp_path / "train.py"), "-f",
                             str(tmp_path / "logs" / "x"), "-conf", "/elsewhere/a.yml", "--seed", "3"])
    assert line == ".venv/bin/python train.py -f logs/x -conf /elsewhere/a.yml --seed 3"
    monkeypatch.setattr(sys, "argv", [str(tmp_path / "train.py"), "--algo", "sac"])
    assert _config("--algo", "sac").command == "train.py --algo sac"  # what config.yml records


def test_next_run_folder(tmp_path):
    assert next_run_folder(tmp_path, "td3", ENV) == tmp_path / "td3" / f"{ENV}_1"
    assert next_run_folder(tmp_path, "td3", ENV) == tmp_path / "td3" / f"{ENV}_2"
    (tmp_path / "td3" / f"{ENV}_7").mkdir()
    (tmp_path / "td3" / f"{ENV}_old").mkdir()
    assert next_run_folder(tmp_path, "td3", ENV) == tmp_path / "td3" / f"{ENV}_8"
    assert next_run_folder(tmp_path, "sac", ENV) == tmp_path / "sac" / f"{ENV}_1"
    assert all(p.is_dir() for p in (tmp_path / "td3").iterdir())


def test_run_id_chooses_the_folder_and_refuses_an_existing_run(tmp_path, yamls, capsys):
    assert next_run_folder(tmp_path, "td3", ENV, run_id=5) == tmp_path / "td3" / f"{ENV}_5"
    assert next_run_folder(tmp_path, "td3", ENV, run_id=5) == tmp_path / "td3" / f"{ENV}_5"  # no run in it yet
    run = train_from_argv(_args("sac", tmp_path, yamls["sac"], 60, "--run-id", "3"))
    assert run == tmp_path / "sac" / f"{ENV}_3" and _progress(run) == 60
    with pytest.raises(SystemExit) as again:
        train_from_argv(_args("sac", tmp_path, yamls["sac"], 60, "--run-id", "3"))
    assert again.value.code == 2 and "continue it with --resume" in capsys.readouterr().err
    for bad in (["--run-id", "0"], ["--run-id", "2", "--resume", str(run)]):
        with pytest.raises(SystemExit) as refused:
            train_from_argv(_args("sac", tmp_path, yamls["sac"], 60, *bad))
        assert refused.value.code == 2 and "run" in capsys.readouterr().err


# -- resume ----------------------------------------------------------------------------------------
def test_resume_continues_steps_and_buffer(tmp_path, yamls, capsys):
    run = train_from_argv(_args("sac", tmp_path, yamls["sac"], 200))
    assert _progress(run) == 200
    first_buffer = _buffer_size(run)
    assert first_buffer == 200
    config_before = (run / "config.yml").read_text()
    capsys.readouterr()
    # A resumed run's settings are its own config.yml, whatever the flags other than -n say.
    resumed = _config("--resume", str(run), "--algo", "td3", "--seed", "9", "--eval-episodes", "5", "-n", "400")
    assert resumed.resume == run and resumed.n_timesteps == 400
    assert resumed.run_settings() == {**yaml.safe_load(config_before), "n_timesteps": 400}

    again = train_from_argv(["--resume", str(run), "-n", "400", "--eval-freq", "0", "--eval-episodes", "1",
                             "--save-freq", "100", "--final-eval-episodes", "0", "--no-progress"])
    out = capsys.readouterr().out
    assert again == run
    assert f"resuming {run} at 200 steps" in out
    assert sorted(p.name for p in run.parent.iterdir()) == [f"{ENV}_1"]  # no new run folder
    assert _progress(run) == 400
    assert load_model(run / f"{ENV}.zip").num_timesteps == 400
    assert _buffer_size(run) == 400 > first_buffer  # the first run's transitions were reloaded
    assert (run / "config.yml").read_text() == config_before
    assert np.load(run / "evaluations.npz")["timesteps"].tolist() == [200, 400]  # the curve goes on
    assert yaml.safe_load((run / "timing.yml").read_text())["num_timesteps"] == 400

    # Resuming a finished run (given by its model file) trains no further.
    train_from_argv(["--resume", str(run / f"{ENV}.zip"), "--eval-freq", "0", "--final-eval-episodes", "0",
                     "--no-progress"])
    assert "resuming" in capsys.readouterr().out
    assert _progress(run) == 400


def test_resume_reads_the_algorithm_of_the_run(trained, tmp_path):
    run = shutil.copytree(trained("td3"), tmp_path / "td3" / f"{ENV}_1")
    train_from_argv(["--resume", str(run), "-n", "300", "--eval-freq", "0", "--final-eval-episodes", "0",
                     "--no-progress"])
    assert _progress(run) == 300
    assert type(load_model(run / f"{ENV}.zip")).__name__ == "TD3"


# -- demonstrations --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    from agents.recording import record_demos

    path = tmp_path_factory.mktemp("demos") / "scripted"
    rec = record_demos(2, env_kwargs={"start_layers": 17}, path_or_id=path, progress=False)
    assert rec.episodes == 2 and rec.transitions > 0
    return path, rec


def test_demos_seed_the_buffer_and_pretrain(demos, tmp_path, yamls, capsys):
    path, rec = demos
    run = train_from_argv(_args("sac", tmp_path, yamls["sac"], 200, "--demos", str(path), "--pretrain-epochs", "1"))
    out = capsys.readouterr().out
    assert f"demonstrations: 2 episodes from {path}" in out
    assert f"replay buffer seeded with {rec.transitions} demonstration transitions" in out
    assert "policy pretrained for 1 epochs" in out
    assert yaml.safe_load((run / "config.yml").read_text())["demos"] == str(path)
    assert _progress(run) == 200
    assert _buffer_size(run) == rec.transitions + 200
    env = gym.make(ENV, start_layers=17)
    try:
        load_policy(str(run / f"{ENV}.zip"), env)
    finally:
        env.close()


@pytest.mark.parametrize("ray", [[], ["--ray-address", "local:1"]], ids=["serial", "ray"])
def test_demos_of_the_yaml_are_recorded_when_missing(ray, tmp_path, capsys):
    path = tmp_path / "dart"
    spec = {"path": str(path), "episodes": 1, "noise": 0.3, "suction_flip": 0.02, "seed": 3}
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", demos=spec, pretrain_epochs=1))
    train_from_argv(_args("sac", tmp_path, conf, 60, *ray))
    out = capsys.readouterr().out
    assert f"recording 1 expert episodes into {path}" in out and "replay buffer seeded with 40" in out
    from agents.dataset import load_demos

    (episode,) = load_demos(path)
    assert episode.infos["expert_action"].shape == (41, 5)  # a DART recording: labels beside actions
    train_from_argv(_args("sac", tmp_path, conf, 60))  # the second run reuses the dataset
    out = capsys.readouterr().out
    assert "recording" not in out and "replay buffer seeded with 40" in out


def test_a_clone_only_run_is_evaluated_and_saved(demos, tmp_path, yamls, capsys):
    from agents.sweep import run_state

    path, rec = demos
    run = train_from_argv(_args("sac", tmp_path, yamls["sac"], 0, "--demos", str(path), "--pretrain-epochs", "1"))
    out = capsys.readouterr().out
    assert "policy pretrained for 1 epochs" in out and "replay buffer seeded" not in out  # nothing samples it
    assert "[eval] 0 steps: success" in out and (run / "best_model.zip").is_file()
    assert _progress(run) == 0 and read_evaluations(run)[0] == [0]
    assert run_state(run, ENV, 0, final_eval_episodes=0) == "finished"


def test_a_list_of_datasets_is_pooled(demos, tmp_path, capsys):
    path, rec = demos
    spec = {"path": str(tmp_path / "more"), "episodes": 1, "seed": 5, "env_kwargs": {"start_layers": 16}}
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", demos=[str(path), spec], pretrain_epochs=1))
    train_from_argv(_args("sac", tmp_path, conf, 60))
    out = capsys.readouterr().out
    assert f"demonstrations: 2 episodes from {path}" in out and "recording 1 expert episodes into" in out
    from agents.dataset import load_demos

    added = rec.transitions + sum(len(ep.actions) for ep in load_demos(spec["path"]))
    assert f"replay buffer seeded with {added} demonstration transitions" in out


@pytest.mark.parametrize("bad", [[{"episodes": 3}], [3]])
def test_a_bad_demos_entry_is_refused(bad, tmp_path, capsys):
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", demos=bad, pretrain_epochs=1))
    with pytest.raises(SystemExit) as exit_info:
        train_from_argv(_args("sac", tmp_path, conf, 60))
    assert exit_info.value.code == 2
    assert "a demos entry must be a dataset path or a mapping with a 'path'" in capsys.readouterr().err
    assert not list(tmp_path.glob("sac/*"))  # refused before a run folder is made


def test_demo_anchor_from_the_yaml(demos, tmp_path, capsys):
    path, rec = demos
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", hold_actor_steps=100, bc_steps=1))
    run = train_from_argv(_args("sac", tmp_path, conf, 150, "--demos", str(path), "--pretrain-epochs", "1"))
    assert _progress(run) == 150
    assert (run / "demos_timing.yml").exists()
    for algo, extra, message in (("sac", [], "need demonstrations"), ("ppo", ["--demos", str(path)], "off-policy")):
        conf = _write_yaml(tmp_path / f"{algo}_bad.yml", _tiny_hyperparams(algo, hold_actor_steps=10))
        with pytest.raises(SystemExit) as exc:
            train_from_argv(_args(algo, tmp_path, conf, 100, *extra))
        assert exc.value.code == 2 and message in capsys.readouterr().err
    assert sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.glob("*/*_*")) == [f"sac/{ENV}_1"]


_DAGGER = {"rounds": 2, "episodes": 1, "epochs": 1, "env_kwargs": {"blocks_per_episode": 1, "start_layers": 17}}


def test_dagger_rounds_after_the_clone_and_their_resume(demos, tmp_path, monkeypatch, capsys):
    from agents import dagger
    from agents.dataset import load_demos
    from agents.sweep import run_state

    path, rec = demos
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", dagger={**_DAGGER, "rounds": 3}))
    real_round = dagger.dagger_round

    before_round_1 = {}

    def stop_in_round_1(model, pool, settings, round_index, *args, **kwargs):
        if round_index == 1:  # as Ctrl-C in the second round's refit: its steps counted, the actor half fitted
            before_round_1.update({k: v.clone() for k, v in model.policy.actor.state_dict().items()})
            model.num_timesteps += 999
            with torch.no_grad():
                for parameter in model.policy.actor.parameters():
                    parameter.add_(1.0)
            raise KeyboardInterrupt
        return real_round(model, pool, settings, round_index, *args, **kwargs)

    monkeypatch.setattr(dagger, "dagger_round", stop_in_round_1)
    argv = _args("sac", tmp_path, conf, 0, "--demos", str(path), "--pretrain-epochs", "1", "--eval-freq", "1")
    run = train_from_argv(argv)
    out = capsys.readouterr().out
    (first,) = dagger.rounds_done(run)
    assert re.search(r"\[dagger\] round 0: [01]/1 episodes completed", out) and "interrupted" in out
    assert first["pool_transitions"] == rec.transitions + first["learner_steps"]
    saved = load_model(run / f"{ENV}.zip")
    assert _progress(run) == first["learner_steps"] == saved.num_timesteps > 0
    # The interrupted round left nothing behind: the saved policy is round 0's, for the resume to redo round 1.
    assert all(torch.equal(v, before_round_1[k]) for k, v in saved.policy.actor.state_dict().items())
    # The clone is evaluated at 0, the policy after round 0 at its learner's steps.
    assert read_evaluations(run)[0] == [0, first["learner_steps"]]
    assert run_state(run, ENV, 0, final_eval_episodes=0) == "partial"  # a round is missing
    (episode,) = load_demos(str(run / "dagger" / "round_0"))
    assert episode.infos["expert_action"].shape == (len(episode.actions) + 1, 5)  # the expert labelled each state
    assert (run / "dagger" / "learner_0.zip").is_file()

    monkeypatch.setattr(dagger, "dagger_round", real_round)
    train_from_argv(["--resume", str(run), "--eval-freq", "0", "--final-eval-episodes", "0", "--no-progress"])
    out = capsys.readouterr().out
    first_again, second, third = dagger.rounds_done(run)
    assert first_again == first and "[dagger] round 1:" in out and "round 0:" not in out
    assert second["pool_transitions"] == first["pool_transitions"] + second["learner_steps"]  # round 0 reloaded
    assert second["num_timesteps"] == first["learner_steps"] + second["learner_steps"]
    assert third["num_timesteps"] == second["num_timesteps"] + third["learner_steps"] == _progress(run)
    # With --eval-freq 0 no round is evaluated after it: only the run's end (after round 2) is.
    assert read_evaluations(run)[0] == [0, first["learner_steps"], third["num_timesteps"]]
    assert run_state(run, ENV, 0, final_eval_episodes=0) == "finished"


@pytest.mark.parametrize("check_score, check_completes", [((0, 0), False), ((1, -9), False), ((1, -5), True),
                                                          ((2, -50), True)])
def test_dagger_keeps_the_rounds_policy_unless_the_refit_builds_as_well(check_score, check_completes, demos,
                                                                          tmp_path, monkeypatch, capsys):
    from agents import dagger
    from agents.dagger import rounds_done
    from agents.dataset import load_demos

    path, rec = demos
    judged = []

    def unaided(episodes):  # the round's policy: 1 build alone, 5 expert steps; the refit's as the test says
        judged.append(len(episodes))
        return (1, -5) if len(judged) == 1 else check_score

    monkeypatch.setattr(dagger, "_unaided", unaided)
    entry = {**_DAGGER, "rounds": 1, "accept": "better", "learning_rate": 0.0001}
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", dagger=entry))
    run = train_from_argv(_args("sac", tmp_path, conf, 0, "--demos", str(path), "--pretrain-epochs", "1"))
    out = capsys.readouterr().out
    (record,) = rounds_done(run)
    (check,) = load_demos(str(run / "dagger" / "check_0"))
    assert check.infos["expert_action"].shape == (len(check.actions) + 1, 5)  # the refit's build, labelled
    assert judged == [1, 1]  # the round's build, then the refit's
    assert record["refit_kept"] is check_completes and record["check_steps"] == len(check.actions)
    assert record["num_timesteps"] == record["learner_steps"] + record["check_steps"] == _progress(run)
    assert ("so it replaces the round's policy" if check_completes else "does not replace") in out
    final = load_model(run / f"{ENV}.zip").policy.actor.state_dict()
    for name, model_path in (("round's policy", "learner_0.zip"), ("refit", "check_0.zip")):
        same = all(torch.equal(v, load_model(run / "dagger" / model_path).policy.actor.state_dict()[k])
                   for k, v in final.items())
        assert same is (check_completes == (name == "refit")), name


def test_a_build_the_expert_helped_does_not_count_as_completed_alone():
    from types import SimpleNamespace

    from agents.dagger import _unaided

    own, expert = np.zeros((3, 6), np.float32), np.ones((4, 6), np.float32)  # labels: one per state

    def episode(success: bool, helped: bool):
        actions = expert[1:].copy() if helped else own
        actions[0] = 0.5  # the policy's own first step either way
        return SimpleNamespace(actions=actions, infos={"expert_action": expert, "is_success": [False, success]})

    builds = [episode(True, False), episode(True, True), episode(False, False), episode(True, False)]
    assert _unaided(builds) == (2, -2)  # the helped build: the expert's 2 steps after the policy's first


@pytest.mark.parametrize("entry, message", [
    ({"rounds": 1}, "dagger rounds start from a clone"),  # no demonstrations
    ({"rounds": -1}, "dagger.rounds must be an int in [0, 100], got -1"),
    ({"rounds": 1, "every": 2}, "dagger has unknown keys ['every']"),
    ({"rounds": 1, "refit": "warm"}, "dagger.refit must be one of fresh, continue, got 'warm'"),
    ({"rounds": 1, "accept": "best"}, "dagger.accept must be one of always, better, got 'best'"),
    ({"rounds": 1, "learning_rate": 0.0}, "dagger.learning_rate must be a number in [1e-06, 0.1], got 0.0"),
    ({"rounds": 1, "accept": "better", "episodes": 600}, "dagger.episodes must be an int in [1, 500], got 600"),
])
def test_a_bad_dagger_entry_is_refused(entry, message, tmp_path, capsys):
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", dagger=entry))
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("sac", tmp_path, conf, 0))
    assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not list(tmp_path.glob("sac/*"))  # refused before a run folder is made


def test_a_bad_suction_loss_is_refused(tmp_path, capsys):
    conf = _write_yaml(tmp_path / "sac.yml", _tiny_hyperparams("sac", bc_suction_loss="hinge"))
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("sac", tmp_path, conf, 0))
    assert exc.value.code == 2 and "bc_suction_loss must be one of ['mse', 'logistic'], got 'hinge'" in \
        capsys.readouterr().err
    assert not list(tmp_path.glob("sac/*"))


def test_yaml_names_the_features_extractor(tmp_path, capsys):
    from agents.features import JengaFeatures

    hp = _tiny_hyperparams("sac")
    hp["policy_kwargs"]["features_extractor_class"] = "agents.features.JengaFeatures"
    run = train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "ok.yml", hp), 60))
    assert isinstance(load_model(run / f"{ENV}.zip").actor.features_extractor, JengaFeatures)
    hp["policy_kwargs"]["features_extractor_class"] = "agents.features.NoSuchThing"
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "bad.yml", hp), 60))
    assert exc.value.code == 2
    assert "cannot import 'agents.features.NoSuchThing': give it as package.module.Name" in capsys.readouterr().err


def test_yaml_takes_rl_zoo_policy_kwargs_string(tmp_path, capsys):
    """The form rl-zoo's Optuna search writes: one entry runs under both trainers."""
    from torch import nn

    hp = _tiny_hyperparams("ppo", policy_kwargs="dict(net_arch=dict(pi=[16], vf=[24]), activation_fn=nn.ReLU)")
    run = train_from_argv(_args("ppo", tmp_path, _write_yaml(tmp_path / "zoo.yml", hp), 64))
    policy = load_model(run / f"{ENV}.zip").policy
    assert policy.activation_fn is nn.ReLU and policy.net_arch == {"pi": [16], "vf": [24]}
    hp["policy_kwargs"] = "dict(net_arch=[16], activation_fn=nn.NoSuchLayer)"
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("ppo", tmp_path, _write_yaml(tmp_path / "bad.yml", hp), 64))
    assert exc.value.code == 2
    assert "policy_kwargs 'dict(net_arch=[16], activation_fn=nn.NoSuchLayer)' is not an expression" in (
        capsys.readouterr().err)


@pytest.fixture(scope="module")
def yaml_vs_flags(demos, tmp_path_factory):
    """A run whose YAML sets pretrain_epochs 3 and eval_episodes 2 while the command line says 1 and 1."""
    import contextlib
    import io

    folder = tmp_path_factory.mktemp("override")
    conf = _write_yaml(folder / "sac.yml", _tiny_hyperparams("sac", pretrain_epochs=3, eval_episodes=2))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        run = train_from_argv(_args("sac", folder, conf, 200, "--demos", str(demos[0]), "--pretrain-epochs", "1")
                   + ["--eval-episodes", "1"])
    return run, out.getvalue()


def test_pretrain_epochs_flag_wins_over_yaml(yaml_vs_flags):
    run, out = yaml_vs_flags
    assert "for 1 epochs" in out, out


def test_eval_episodes_flag_wins_over_yaml(yaml_vs_flags):
    run, out = yaml_vs_flags
    assert np.load(run / "evaluations.npz")["successes"].shape[1] == 1


# -- the closing comparison ------------------------------------------------------------------------
def test_final_comparison_with_the_scripted_expert(tmp_path, yamls, capsys):
    args = _args("sac", tmp_path, yamls["sac"], 200)
    args[args.index("--final-eval-episodes") + 1] = "2"
    run = train_from_argv(args + ["--eval-seed", "3"])
    out = capsys.readouterr().out
    assert "evaluating the learned policy beside the scripted expert on 2 seeds" in out
    model = str(run / f"{ENV}.zip")
    for name in ("results.json", "results.md", "success.png"):
        assert (run / "comparison" / name).is_file()
    data = json.loads((run / "comparison" / "results.json").read_text())
    assert list(data["episodes"]) == [model, "scripted"] == list(data["summary"])
    for name in (model, "scripted"):
        assert [e["seed"] for e in data["episodes"][name]] == [3, 4]
        assert [e["start_layers"] for e in data["episodes"][name]] == [17, 17]
        assert data["summary"][name]["episodes"] == 2
    assert data["settings"]["episodes"] == 2 and data["settings"]["seed"] == 3
    assert data["settings"]["env_kwargs"]["start_layers"] == 17


def test_final_comparison_of_ppo(tmp_path, yamls):
    args = _args("ppo", tmp_path, yamls["ppo"], 64, "--n-envs", "1")
    args[args.index("--final-eval-episodes") + 1] = "1"
    run = train_from_argv(args)
    assert (run / "comparison" / "results.json").is_file()


# -- parallel environments -------------------------------------------------------------------------
def test_train_py_with_two_envs(tmp_path, yamls):
    """PPO's YAML asks for 2 environments (subprocesses): through train.py."""
    proc = subprocess.run([sys.executable, "train.py", *_args("ppo", tmp_path, yamls["ppo"], 128)], cwd=REPO,
                          capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr[-3000:]
    run = tmp_path / "ppo" / f"{ENV}_1"
    assert yaml.safe_load((run / "config.yml").read_text())["n_envs"] == 2
    assert _progress(run) == 128  # one rollout of 64 steps in each of the 2 environments
    assert f"saved {run / (ENV + '.zip')}" in proc.stdout


def test_in_process_training_with_two_envs(tmp_path, yamls):
    run = train_from_argv(_args("ppo", tmp_path, yamls["ppo"], 128, "--n-envs", "2"))
    assert _progress(run) == 128


# -- Ctrl-C / kill ---------------------------------------------------------------------------------
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupt_saves_and_exits_cleanly(sig, tmp_path, yamls):
    args = _args("sac", tmp_path, yamls["sac"], 100_000)
    args[args.index("--save-freq") + 1] = "100000"  # the model on disk comes from the interrupt, not a checkpoint
    run = tmp_path / "sac" / f"{ENV}_1"
    # SIGINT at its default disposition in the child, so Python turns it into KeyboardInterrupt even
    # when the test runner was started with SIGINT ignored (a background job).
    proc = subprocess.Popen([sys.executable, "train.py", *args], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        # Wait for learn() itself (its TensorBoard log), not the set-up before it, which a loaded machine slows.
        deadline = time.monotonic() + 120
        while not any((run / "tb").rglob("events.out.tfevents.*")):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "training did not start within 120 s"
            time.sleep(0.2)
        time.sleep(3)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0, err[-3000:]
    assert "interrupted at" in out and "saving" in out
    assert "Traceback" not in err
    steps = _progress(run)
    assert 0 < steps < 100_000
    assert f"saved {run / (ENV + '.zip')} ({steps} steps" in out
    model = load_model(run / f"{ENV}.zip")
    assert model.num_timesteps == steps
    # The buffer was saved too (an interrupt between counting a step and storing it loses that one).
    assert min(steps, 2000) - 1 <= _buffer_size(run) <= min(steps, 2000)
    assert not (run / "comparison").exists()  # no closing comparison after an interrupt


# -- bad arguments ---------------------------------------------------------------------------------
@pytest.mark.parametrize("argv, message", [
    (["--algo", "foo"], "argument --algo: invalid choice: 'foo'"),
    (["-n", "-1"], "--n-timesteps must be >= 0, got -1"),
    (["--n-envs", "0"], "--n-envs must be >= 1, got 0"),
    (["--eval-freq", "-1"], "--eval-freq must be >= 0, got -1"),
    (["--save-freq", "-5"], "--save-freq must be >= 0, got -5"),
    (["--eval-episodes", "-1"], "--eval-episodes must be >= 0"),
    (["--final-eval-episodes", "-1"], "--final-eval-episodes must be >= 0"),
    (["--pretrain-epochs", "-1"], "--pretrain-epochs must be >= 0"),
    (["--demos", "missing/path"], "--demos 'missing/path' does not exist"),
    (["--env-kwargs", "badentry"], "--env-kwargs entries must look like key:value, got 'badentry'"),
    (["--hyperparams", "missing.yml"], "hyperparameter file 'missing.yml' does not exist"),
    (["--env", "NoSuchEnv-v0"], "has no entry for 'NoSuchEnv-v0'"),
    (["--resume", "{tmp}"], "--resume '{tmp}': no config.yml"),
])
def test_bad_arguments(argv, message, tmp_path, capsys):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    message = message.replace("{tmp}", str(tmp_path))
    logs = tmp_path / "logs"
    with pytest.raises(SystemExit) as info:
        train_from_argv(["-f", str(logs), "--no-progress", *argv])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert message in err
    assert "error:" in err
    assert not list(logs.glob("*/*_*"))  # no run folder made


def test_bad_arguments_on_the_command_line(tmp_path):
    for argv, message in ((["--algo", "foo"], "invalid choice"),
                          (["-conf", str(tmp_path / "missing.yml")], "does not exist")):
        proc = subprocess.run([sys.executable, "train.py", "-f", str(tmp_path / "logs"), *argv], cwd=REPO,
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, proc.stderr
        assert message in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "logs" / "sac").exists() or not list((tmp_path / "logs" / "sac").iterdir())


def test_learning_curves_of_several_runs(tmp_path, capsys):
    from agents.curves import load_curve
    from agents.curves import main as curves

    for name, rate in (("a", 0.2), ("b", 0.9)):
        (tmp_path / name).mkdir()
        successes = (np.random.default_rng(0).random((3, 20)) < rate).astype(float)
        np.savez(tmp_path / name / "evaluations.npz", timesteps=np.array([0, 500, 1000]), successes=successes)
    steps, successes = load_curve(tmp_path / "b")
    assert steps.tolist() == [0, 500, 1000] and successes.shape == (3, 20)
    out = tmp_path / "c.png"
    assert curves([f"A={tmp_path / 'a'}", f"B={tmp_path / 'b'}", "--output", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "wrote" in capsys.readouterr().out
    for bad, message in (([f"{tmp_path / 'a'}"], "expected LABEL=RUN_DIR"), ([f"X={tmp_path}"], "no evaluations.npz")):
        with pytest.raises(SystemExit):
            curves(bad + ["--output", str(tmp_path / "d.png")])
        assert message in capsys.readouterr().err


@pytest.mark.parametrize("algo", ["sac", "td3", "ppo"])
def test_exported_model_acts_like_the_trained_one(algo, trained, tmp_path, capsys):
    from agents.policies import main as export

    source = trained(algo) / f"{ENV}.zip"
    out = tmp_path / "m.zip"
    export([str(source), str(out)])
    assert "wrote" in capsys.readouterr().out and out.stat().st_size < source.stat().st_size
    original, copy = load_model(source), load_model(out)
    env = gym.make(ENV, start_layers=17, steps_per_block=EPISODE_STEPS)
    try:
        obs = [env.reset(seed=s)[0] for s in range(3)]
    finally:
        env.close()
    for o in obs:
        np.testing.assert_array_equal(copy.predict(o, deterministic=True)[0],
                                      original.predict(o, deterministic=True)[0])
    with pytest.raises(SystemExit) as exc:
        export([str(tmp_path / "missing.zip"), str(tmp_path / "x.zip")])
    assert exc.value.code == 2 and "does not exist" in capsys.readouterr().err


# -- chained periodic evaluation -------------------------------------------------------------------
class _ExpertModel:
    """The scripted expert dressed as an SB3 model for the evaluation callback."""

    def __init__(self, env):
        from stable_baselines3.common.logger import configure

        from agents.scripted import ScriptedExpert

        self.expert = ScriptedExpert.for_env(env)
        self.logger = configure(None, [])
        self.saved: list[str] = []

    def predict(self, obs, deterministic=True):
        return self.expert.predict(obs)

    def save(self, path, *args, **kwargs):
        self.saved.append(str(path))
        Path(path).write_bytes(b"model")


def test_chained_evaluation_tracks_and_selects_on_chaining(tmp_path, monkeypatch, capsys):
    import agents.callbacks as callbacks

    # A short "whole build" (the top layer) keeps the test fast; the real one is TOWER_KWARGS.
    monkeypatch.setattr(callbacks, "TOWER_KWARGS", {"blocks_per_episode": 3, "start_layers": 17, "start_held": 0.0})
    monkeypatch.setattr(callbacks, "save_model", lambda model, path, with_buffer=True: model.save(path))
    chain = callbacks.ChainEval(episodes=1, env_kwargs={"blocks_per_episode": 2, "start_layers": 16}, tower_every=2,
                                towers=2)
    evaluator = callbacks.SuccessEval(tmp_path, ENV, {"start_layers": 17}, 100, 2, seed=0, chain=chain)
    model = _ExpertModel(evaluator.env)
    evaluator.model = model
    try:
        for steps in (0, 100, 200):
            evaluator.num_timesteps = steps
            assert evaluator.evaluate() == 1.0  # the expert places both chained blocks
    finally:
        evaluator.close()
    out = capsys.readouterr().out
    assert "chained: 100% of blocks placed over 1 episodes" in out and "whole builds: " in out
    assert read_evaluations(tmp_path) == ([0, 100, 200], [[1.0, 1.0]] * 3)
    assert read_evaluations(tmp_path, "chain") == ([0, 100, 200], [[1.0]] * 3)
    assert read_block_outcomes(tmp_path, "chain") == [[1.0, 1.0]] * 3
    # Every second evaluation adds two builds; their blocks' outcomes are kept whatever they achieved.
    tower_steps, tower_success = read_evaluations(tmp_path, "tower")
    tower_blocks = read_block_outcomes(tmp_path, "tower")
    assert tower_steps == [0, 200] and [len(s) for s in tower_success] == [2, 2]
    assert [len(b) for b in tower_blocks] == [6, 6]
    assert all(sum(s) <= sum(b) / 3 for s, b in zip(tower_success, tower_blocks, strict=True))  # built: 3 placed
    assert len(model.saved) == 3  # ties go to the later model
    # A resumed run's evaluator reads the tracks back and keeps the best score.
    again = callbacks.SuccessEval(tmp_path, ENV, {"start_layers": 17}, 100, 2, seed=0, chain=chain)
    try:
        assert again.best == 1.0 and again.tracks["tower"][0] == [0, 200]
    finally:
        again.close()


def test_chained_block_outcomes_are_kept_episode_by_episode(tmp_path):
    from types import SimpleNamespace

    import agents.callbacks as callbacks
    from agents.runs import read_episode_steps
    from agents.sweep_summary import _towers

    evaluator = SimpleNamespace(tracks={"tower": ([], [], [], [])}, num_timesteps=7, run=tmp_path)
    results = [SimpleNamespace(success=False, blocks_placed=1, blocks_to_place=3, steps=600),
               SimpleNamespace(success=True, blocks_placed=3, blocks_to_place=3, steps=330)]
    assert callbacks.SuccessEval._record(evaluator, "tower", results) == pytest.approx(4 / 6)
    blocks = np.asarray(read_block_outcomes(tmp_path, "tower")[0]).reshape(2, 3)
    assert blocks.sum(axis=1).tolist() == [1.0, 3.0]  # each build's own count, in order
    assert read_evaluations(tmp_path, "tower") == ([7], [[0.0, 1.0]])
    assert read_episode_steps(tmp_path, "tower") == [[600, 330]]
    towers = _towers(tmp_path, -1)
    assert towers["complete"] == 1 and towers["steps_per_block"] == pytest.approx(110.0)  # 330 steps, 3 blocks
    # A run whose earlier evaluations had no steps keeps them unrecorded, not misaligned.
    old = SimpleNamespace(tracks={"tower": ([0], [[1.0, 1.0]], [[1.0] * 6], [])}, num_timesteps=9, run=tmp_path / "o")
    old.run.mkdir()
    callbacks.SuccessEval._record(old, "tower", results)
    assert read_episode_steps(old.run, "tower") == [] and _towers(old.run, -1)["steps_per_block"] is None


def test_chain_eval_entry_is_checked_before_a_run_folder(tmp_path, capsys):
    hp = _tiny_hyperparams("sac")
    hp["chain_eval"] = {"episodes": 1, "every": 3}
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "bad.yml", hp), 60))
    assert exc.value.code == 2 and "chain_eval has unknown keys ['every']" in capsys.readouterr().err
    hp["chain_eval"] = {"episodes": 1, "tower_every": 1, "towers": 0}
    with pytest.raises(SystemExit):
        train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "bad.yml", hp), 60))
    assert "chain_eval.towers must be an int in [1, 1000], got 0" in capsys.readouterr().err
    assert not (tmp_path / "sac").exists() or not list((tmp_path / "sac").iterdir())


def test_every_shipped_entry_names_a_registered_id_and_makes_a_config():
    # rl-zoo's layout: one file per algorithm, one entry per environment id (the ladder's included).
    seen = set()
    for path in sorted((REPO / "hyperparams").glob("*.yml")):
        algo = path.stem.split("_")[0]
        for env_id in yaml.safe_load(path.read_text()):
            assert env_id in jenga_gym.ENV_IDS, f"{path.name}: {env_id!r} is not a registered id"
            config = _config("--algo", algo, "--env", env_id, "-conf", str(path))
            assert config.env_id == env_id and config.algo == algo
            seen.add(env_id)
    assert {"JengaPlace-v1", "JengaPickAndPlace-v1", "JengaLayer-v1", "JengaPlaceDense-v1"} <= seen


def test_a_run_without_evaluation_episodes_draws_no_empty_curve(yamls, tmp_path):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # a mean over no episode would warn
        run = train_from_argv([*_args("sac", tmp_path, yamls["sac"], 0)[:-2], "--eval-episodes", "0",
                               "--env-kwargs", "start_layers:17"])
    assert (run / f"{ENV}.zip").is_file() and not (run / "learning_curve.png").exists()


def test_a_yaml_may_name_a_policy_class(tmp_path, capsys):
    # The ensemble clone's YAML names agents.ensemble.EnsembleSACPolicy; the saved model keeps it.
    hp = _tiny_hyperparams("sac", policy="agents.ensemble.EnsembleSACPolicy")
    hp["policy_kwargs"] = {**hp["policy_kwargs"], "ensemble_size": 2}
    run = train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "ensemble.yml", hp), 60))
    actor = load_model(run / f"{ENV}.zip").policy.actor
    assert type(actor).__name__ == "EnsembleActor" and actor.ensemble_size == 2
    hp["policy"] = "agents.ensemble.NoSuchPolicy"
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("sac", tmp_path / "bad", _write_yaml(tmp_path / "bad.yml", hp), 60))
    assert exc.value.code == 2 and "cannot import 'agents.ensemble.NoSuchPolicy'" in capsys.readouterr().err


def test_the_yaml_expert_entry_records_the_demos_and_labels_the_dagger_rounds(tmp_path, monkeypatch, capsys):
    from agents import recording
    from agents.scripted import ExpertSettings

    seen = []
    real_record = recording.record_demos

    def spy(*args, **kwargs):
        seen.append(kwargs.get("expert_settings"))
        return real_record(*args, **kwargs)

    monkeypatch.setattr(recording, "record_demos", spy)
    demos = {"path": str(tmp_path / "demos"), "episodes": 1, "seed": 0}
    hp = _tiny_hyperparams("sac", expert={"grasp": "continuous"}, demos=demos, pretrain_epochs=1,
                           dagger={**_DAGGER, "rounds": 1})
    train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "sac.yml", hp), 0))
    assert seen == [ExpertSettings(grasp="continuous")] * 2  # the demonstrations, then the round's labels
    hp["expert"] = {"grip": "continuous"}
    with pytest.raises(SystemExit) as exc:
        train_from_argv(_args("sac", tmp_path / "bad", _write_yaml(tmp_path / "bad.yml", hp), 0))
    assert exc.value.code == 2 and "unknown expert setting(s) ['grip']" in capsys.readouterr().err


def test_a_camera_policy_clones_demonstrations_recorded_with_the_state(tmp_path, capsys, monkeypatch):
    # The expert reads the state, so a camera policy's demonstrations are recorded with obs_mode
    # "state+rgbd"; the image-only model sees the proprioception and the images of them.
    camera = [{"name": "scene", "width": 40, "height": 40}]  # NatureCNN's smallest input is 36 px
    demos = {"path": str(tmp_path / "pixels"), "episodes": 1, "seed": 0,
             "env_kwargs": {"obs_mode": "state+rgbd", "cameras": camera}}
    hp = _tiny_hyperparams("sac", demos=demos, pretrain_epochs=1)
    hp["env_kwargs"] = {**hp["env_kwargs"], "obs_mode": "rgbd", "cameras": camera, "camera_renderer": "tiny"}
    hp["policy_kwargs"] = {"net_arch": [32, 32]}  # SB3's CombinedExtractor: a CNN per image (JengaFeatures reads state)
    run = train_from_argv(_args("sac", tmp_path, _write_yaml(tmp_path / "pixels.yml", hp), 0))
    assert "policy pretrained for 1 epochs" in capsys.readouterr().out
    model = load_model(run / f"{ENV}.zip")
    assert model.observation_space["observation"].shape == (27,)
    assert set(model.policy.actor.features_extractor.extractors) >= {"scene_rgb", "scene_depth"}
    # The camera policy's own feature map: train.py fits its auxiliary head to the state the demonstrations kept.
    import agents.cloning
    from agents.dataset import load_demos
    from agents.pixels import auxiliary_targets

    seen = []
    real_clone = agents.cloning.clone_actions

    def clone_and_keep(*args, auxiliary=None, **kwargs):
        seen.append(auxiliary)
        return real_clone(*args, auxiliary=auxiliary, **kwargs)

    monkeypatch.setattr(agents.cloning, "clone_actions", clone_and_keep)
    hp["policy_kwargs"] = {"net_arch": [32, 32], "features_extractor_class": "agents.pixels.PixelFeatures"}
    run = train_from_argv(_args("sac", tmp_path / "keypoints", _write_yaml(tmp_path / "keypoints.yml", hp), 0))
    assert type(load_model(run / f"{ENV}.zip").policy.actor.features_extractor).__name__ == "PixelFeatures"
    state = load_demos(demos["path"])[0].observations["observation"][:-1]
    np.testing.assert_array_equal(seen[0], auxiliary_targets(state))
    # The expert cannot record in the image-only mode, and state demonstrations lack the images.
    for name, env_kwargs, message in (
            ("image_only", {}, "the scripted expert reads the state observation (73 values), this one has 27"),
            ("state", {"obs_mode": "state"}, "the observation has no ['scene_depth', 'scene_rgb']")):
        hp["demos"] = {**demos, "path": str(tmp_path / name), "env_kwargs": env_kwargs}
        with pytest.raises(SystemExit) as exc:
            train_from_argv(_args("sac", tmp_path / f"{name}_runs", _write_yaml(tmp_path / f"{name}.yml", hp), 0))
        assert exc.value.code == 2 and message in capsys.readouterr().err
