"""Demonstrations: recording (agents.recording), the Minari dataset (agents.dataset), the replay buffer and
behaviour cloning (agents.cloning), the command line (agents.demos)."""

from __future__ import annotations

import inspect
import json
import shutil
from pathlib import Path

import gymnasium as gym
import minari
import numpy as np
import pytest
import torch

import jenga_gym  # noqa: F401
from agents.cloning import demo_labels, fill_replay_buffer, pretrain_policy
from agents.dataset import (
    check_dataset_id,
    dataset_id_for,
    episode_metadata,
    episode_seeds,
    folder_dataset_id,
    load_demos,
    open_dataset,
    to_transitions,
)
from agents.demos import build_parser, record_from_argv
from agents.recording import DEMO_SETTINGS, NoisyPolicy, demo_settings, record_demos
from agents.scripted import ExpertSettings, ScriptedExpert

torch.set_num_threads(1)
MAX_LAYERS = 17  # of the single-block task


class FailsFirstEpisode:
    """Idles (so the first episode runs out of time, 200 steps), then is the expert."""

    def __init__(self, idle_steps: int = 200):
        self.idle, self.expert = idle_steps, ScriptedExpert()

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        if self.idle > 0:
            self.idle -= 1
            return np.zeros(5, dtype=np.float32), state
        return self.expert.predict(obs, state, episode_start, deterministic)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    path = tmp_path_factory.mktemp("demos") / "expert_single_block"
    rec = record_demos(3, seed=10, path_or_id=path, progress=False, policy=FailsFirstEpisode())
    return rec, load_demos(path)


@pytest.fixture(scope="module")
def with_failure(tmp_path_factory):
    """Two episodes with the failure kept, as a Minari dataset id in a scratch store."""
    root = tmp_path_factory.mktemp("store")
    rec = record_demos(2, only_success=False, path_or_id="jenga/mixed-v0", root=root, progress=False,
                       policy=FailsFirstEpisode())
    return rec, load_demos("jenga/mixed-v0", root=root)


@pytest.fixture(scope="module")
def env():
    env = gym.make("JengaTower-v0")
    yield env
    env.close()


def test_only_successful_episodes_kept_with_further_seeds(recorded):
    rec, episodes = recorded
    assert (rec.episodes, rec.attempts, rec.successes, rec.seeds) == (3, 4, 3, [11, 12, 13])
    assert rec.success_rate == pytest.approx(0.75)
    assert len(episodes) == 3 and rec.transitions == sum(len(ep) for ep in episodes)
    # The evaluation's seeding: attempt i on layer i mod 18 (the failed attempt 0 was layer 0).
    assert [int(ep.infos["start_layers"][0]) for ep in episodes] == [i % (MAX_LAYERS + 1) for i in (1, 2, 3)]


def test_episode_arrays(recorded, env):
    _, episodes = recorded
    base = env.unwrapped
    for ep in episodes:
        T = len(ep)
        assert 50 < T < 200
        assert ep.observations["observation"].shape == (T + 1, 73)
        assert ep.observations["achieved_goal"].shape == ep.observations["desired_goal"].shape == (T + 1, 6)
        assert ep.actions.shape == (T, 5) and ep.actions.dtype == np.float32
        assert all(env.action_space.contains(a) for a in ep.actions)
        assert ep.rewards.shape == ep.terminations.shape == ep.truncations.shape == (T,)
        assert all(len(v) == T + 1 for v in ep.infos.values())
        # Terminated exactly at the last step, with success; never truncated.
        assert ep.terminations[-1] and not ep.terminations[:-1].any() and not ep.truncations.any()
        assert ep.infos["is_success"][-1] and not ep.infos["is_success"][:-1].any()
        assert ep.rewards[-1] == 0.0 and (ep.rewards[:-1] == -1.0).all()
        # Each reward is compute_reward of the next observation and its info (what HER relabels with).
        info = {k: np.asarray(v)[1:] for k, v in ep.infos.items()}
        again = base.compute_reward(ep.observations["achieved_goal"][1:], ep.observations["desired_goal"][1:], info)
        np.testing.assert_array_equal(again, ep.rewards)


def test_failures_kept_when_asked(with_failure):
    rec, (failed, ok) = with_failure
    assert (rec.episodes, rec.attempts, rec.successes) == (2, 2, 1)
    assert len(failed) == 200 and failed.truncations[-1] and not failed.terminations.any()
    assert not failed.infos["is_success"].any() and ok.infos["is_success"][-1]


# -- the dataset id, and the episodes' seeds in their metadata -------------------------------------
def test_dataset_id_of_a_folder_is_namespaced(recorded, tmp_path):
    rec, _ = recorded
    assert rec.dataset_id == "jenga/expert-single-block-v0"
    data = Path(rec.path) / "data"
    assert json.loads((data / "metadata.json").read_text())["dataset_id"] == rec.dataset_id
    # Minari opens the folder by path, parses the id and recovers the environment.
    dataset = minari.MinariDataset(str(data))
    assert (dataset.id, dataset.spec.namespace, dataset.spec.dataset_name, dataset.spec.version) == (
        rec.dataset_id, "jenga", "expert-single-block", 0)
    assert dataset.total_episodes == 3 and dataset.total_steps == rec.transitions
    env = dataset.recover_environment()
    try:
        assert env.spec.id == "JengaTower-v0"
    finally:
        env.close()
    # Copied into a Minari store under its id, minari.load_dataset opens it.
    store = tmp_path / "store"
    shutil.copytree(rec.path, store / rec.dataset_id)
    assert open_dataset(rec.dataset_id, root=store).total_steps == rec.transitions


def test_dataset_id_of_a_store_dataset(with_failure):
    rec, _ = with_failure
    root = Path(rec.path).parents[1]  # the store: ROOT/jenga/mixed-v0
    dataset = open_dataset("jenga/mixed-v0", root=root)  # minari.load_dataset
    assert rec.dataset_id == dataset.id == "jenga/mixed-v0"
    dataset.recover_environment().close()
    assert episode_seeds("jenga/mixed-v0", root=root) == rec.seeds == [0, 1]


def test_dataset_id_rules():
    assert folder_dataset_id("out/demos/dart_cartesian_chain6") == "jenga/dart-cartesian-chain6-v0"
    assert folder_dataset_id("out/demos/chain_6-v3") == "jenga/chain-6-v3"  # its own version kept
    assert folder_dataset_id("out/my demos.2") == "jenga/my-demos-2-v0"
    assert dataset_id_for("out/demos/dart_x") == "jenga/dart-x-v0"
    assert dataset_id_for("out/demos/dart_x", "lab/dart-x-v4") == "lab/dart-x-v4"
    assert dataset_id_for("lab/dart-x-v4") == dataset_id_for("lab/dart-x-v4", "lab/dart-x-v4") == "lab/dart-x-v4"
    for bad in ("jenga/no-version", "a/one-letter-namespace-v0", "with space-v0", "jenga/x-v0/"):
        with pytest.raises(ValueError, match=f"dataset id '{bad}' is not a Minari dataset id"):
            check_dataset_id(bad)
    with pytest.raises(ValueError, match="contradicts the destination"):
        dataset_id_for("lab/dart-x-v4", "lab/dart-x-v5")


def test_episode_seeds_in_the_metadata_start_each_episode_again(recorded):
    rec, episodes = recorded
    assert episode_seeds(rec.path) == rec.seeds == [11, 12, 13]
    metadata = episode_metadata(rec.path)
    assert [m["options"]["start_layers"] for m in metadata] == [1, 2, 3]
    env = gym.make("JengaTower-v0")  # a fresh one: the same as the recording's
    try:
        for meta, ep in zip(reversed(metadata), reversed(episodes), strict=True):  # any order
            obs, _ = env.reset(seed=meta["seed"], options=meta["options"])
            for key, value in obs.items():
                np.testing.assert_array_equal(value, ep.observations[key][0], err_msg=key)
    finally:
        env.close()


# -- the recording settings: one place for a YAML demos entry and the flags ----------------------
def test_demo_settings_of_a_demos_entry_and_of_the_flags():
    entry = {"path": "out/demos/x", "episodes": 5, "noise": 0.5, "learner": "m.zip", "env_kwargs": {"a": 1}}
    assert demo_settings(entry) == {"noise": 0.5, "learner": "m.zip"}
    assert demo_settings({"path": "p", "episodes": 1}) == {}
    parser = build_parser()
    args = parser.parse_args(["--episodes", "1", "--noise", "0.5", "--suction-flip", "0.1", "--seed", "7"])
    assert demo_settings(args) == {"noise": 0.5, "suction_flip": 0.1, "seed": 7, "takeover_after": 0}
    assert demo_settings(parser.parse_args(["--episodes", "1", "--learner", "m.zip"]))["learner"] == "m.zip"
    # Every setting is a flag (the dashed name, as agents.sweep writes it) defaulting to record_demos' default.
    defaults = inspect.signature(record_demos).parameters
    flags = {action.dest: action for action in parser._actions}
    for key in DEMO_SETTINGS:
        assert "--" + key.replace("_", "-") in flags[key].option_strings
        assert flags[key].default == defaults[key].default, key
    with pytest.raises(TypeError):
        demo_settings(["noise"])


def test_training_path_records_without_a_bar_when_progress_is_off(tmp_path, capfd):
    from agents.training import load_or_record_demos

    env_kwargs = {"start_layers": MAX_LAYERS}
    quiet = load_or_record_demos({"path": str(tmp_path / "quiet"), "episodes": 1, "seed": 3}, env_kwargs,
                                 progress=False)
    out, err = capfd.readouterr()
    assert len(quiet) == 1 and "recording 1 expert episodes" in out and "({'seed': 3}" in out
    assert "demos:" not in err and "ep/s" not in err and "\r" not in err
    # The bar the flag turns off: on by default.
    load_or_record_demos({"path": str(tmp_path / "bar"), "episodes": 1, "seed": 3}, env_kwargs)
    assert "demos: 100%" in capfd.readouterr().err


def test_transitions(recorded):
    _, episodes = recorded
    tr = to_transitions(episodes)
    n = sum(len(ep) for ep in episodes)
    assert tr["action"].shape == (n, 5) and tr["observation"]["observation"].shape == (n, 73)
    np.testing.assert_array_equal(tr["next_observation"]["achieved_goal"][0],
                                  episodes[0].observations["achieved_goal"][1])
    assert tr["info"]["block_settled"].shape == tr["info"]["reach_distance"].shape == (n,)
    assert tr["terminated"].sum() == 3 and tr["info"]["is_success"].sum() == 3
    assert np.bincount(tr["episode"]).tolist() == [len(ep) for ep in episodes]
    # Cloning's form leaves the next observations out and is otherwise the same.
    lean = to_transitions(episodes, next_observations=False)
    assert "next_observation" not in lean and set(lean) == set(tr) - {"next_observation"}
    np.testing.assert_array_equal(lean["observation"]["observation"], tr["observation"]["observation"])
    np.testing.assert_array_equal(lean["action"], tr["action"])


def test_fill_her_buffer(recorded, with_failure, env):
    from stable_baselines3 import SAC
    from stable_baselines3.her.her_replay_buffer import HerReplayBuffer

    model = SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer, buffer_size=5000, learning_starts=0,
                batch_size=64, device="cpu", seed=0)
    buf = model.replay_buffer
    episodes = recorded[1] + with_failure[1]
    lengths = [len(ep) for ep in episodes]
    assert fill_replay_buffer(model, episodes) == sum(lengths) == buf.size()
    ends = np.cumsum(lengths) - 1
    np.testing.assert_array_equal(np.flatnonzero(buf.dones[: buf.size(), 0]), ends)
    # Only the failed (time-limited) episode counts as a timeout; every step knows its episode.
    np.testing.assert_array_equal(np.flatnonzero(buf.timeouts[: buf.size(), 0]), [ends[3]])
    np.testing.assert_array_equal(buf.ep_length[: buf.size(), 0], np.repeat(lengths, lengths))
    np.testing.assert_array_equal(buf.ep_start[: buf.size(), 0], np.repeat(np.cumsum([0] + lengths[:-1]), lengths))
    # The last step of a successful episode achieved its own goal, settled flag included.
    assert buf.next_observations["achieved_goal"][ends[0], 0, 5] == 1.0
    batch = buf.sample(64)  # relabels with compute_reward on the goals alone
    assert batch.rewards.shape == (64, 1) and set(np.unique(batch.rewards.numpy())) <= {-1.0, 0.0}
    model.learn(10)  # the model's own episodes follow the demonstrations
    assert buf.size() == sum(lengths) + 10


def test_fill_plain_dict_buffer(recorded, env):
    from stable_baselines3 import SAC
    from stable_baselines3.common.buffers import DictReplayBuffer

    model = SAC("MultiInputPolicy", env, buffer_size=2000, device="cpu", seed=0)
    assert type(model.replay_buffer) is DictReplayBuffer
    n = fill_replay_buffer(model, recorded[1])
    assert n == recorded[0].transitions == model.replay_buffer.size()
    assert model.replay_buffer.dones[:n, 0].sum() == 3
    tr = to_transitions(recorded[1])
    np.testing.assert_array_equal(model.replay_buffer.actions[:n, 0], tr["action"])
    np.testing.assert_array_equal(model.replay_buffer.next_observations["observation"][:n, 0],
                                  tr["next_observation"]["observation"])


@pytest.mark.parametrize("algo", ["SAC", "TD3"])
def test_pretrain_moves_the_actor_to_the_demonstrations(recorded, env, algo):
    import stable_baselines3

    model = getattr(stable_baselines3, algo)("MultiInputPolicy", env, device="cpu", seed=0)
    tr = to_transitions(recorded[1])

    def error() -> float:
        actions, _ = model.predict(tr["observation"], deterministic=True)
        return float(np.mean((actions - tr["action"]) ** 2))

    before = error()
    losses = pretrain_policy(model, recorded[1], epochs=5, batch_size=64, learning_rate=3e-3)
    assert len(losses) == 5 and losses[-1] < losses[0]
    assert error() < 0.8 * before
    if algo == "TD3":
        for p, q in zip(model.actor.parameters(), model.actor_target.parameters(), strict=True):
            assert torch.equal(p, q)


def test_cli(tmp_path, capsys):
    out = tmp_path / "cli"
    args = ["--episodes", "1", "--output", str(out), "--env-kwargs", "start_layers:0", "--action-mode", "joint",
            "--no-progress"]
    rec = record_from_argv([*args, "--dataset-id", "lab/cli-joint-v2"])
    printed = capsys.readouterr().out
    assert f"wrote 1 successful episodes ({rec.transitions} transitions) to {out} (dataset id lab/cli-joint-v2)" \
        in printed
    assert open_dataset(out).id == "lab/cli-joint-v2"
    assert "recording: 1/1 episodes successful (100.0%)" in printed
    (ep,) = load_demos(out)
    assert ep.actions.shape == (rec.transitions, 6) and ep.infos["start_layers"][0] == 0
    with pytest.raises(SystemExit) as exc:  # no silent overwrite
        record_from_argv(args)
    assert exc.value.code == 2 and "already exists" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # a negative noise level is refused, not ignored
        record_from_argv(["--episodes", "1", "--output", str(tmp_path / "neg"), "--noise", "-0.1", "--no-progress"])
    assert exc.value.code == 2 and "noise must be a finite number >= 0, got -0.1" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # a dataset id Minari would not take, named
        record_from_argv(["--episodes", "1", "--output", str(tmp_path / "id"), "--dataset-id", "jenga/demos"])
    assert exc.value.code == 2 and "dataset id 'jenga/demos' is not a Minari dataset id" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # an expert setting that does not exist, named with the valid ones
        record_from_argv(["--episodes", "1", "--output", str(tmp_path / "ex"), "--expert", "grip:continuous"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "--expert: unknown expert setting(s) ['grip']" in err and "grasp" in err
    with pytest.raises(SystemExit) as exc:  # a value out of its range
        record_from_argv(["--episodes", "1", "--output", str(tmp_path / "ex"), "--expert", "descent:sideways"])
    assert exc.value.code == 2 and "descent must be one of" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # not key:value
        record_from_argv(["--episodes", "1", "--output", str(tmp_path / "ex"), "--expert", "continuous"])
    assert exc.value.code == 2 and "--expert entries must look like key:value" in capsys.readouterr().err
    with pytest.raises(ValueError, match="contradicts"):
        record_demos(1, {"action_mode": "joint"}, action_mode="cartesian", path_or_id=tmp_path / "x", progress=False)


# -- DART: noise in the executed actions, the expert's actions as labels ------------------------
@pytest.fixture(scope="module")
def noisy(tmp_path_factory):
    path = tmp_path_factory.mktemp("dart") / "dart"
    rec = record_demos(2, {"start_layers": 17}, seed=5, only_success=False, path_or_id=path, progress=False,
                       noise=0.4, suction_flip=0.05)
    return rec, load_demos(path)


def test_noisy_policy_perturbs_the_executed_action_and_keeps_the_label(env):
    obs, _ = env.reset(seed=2)
    expert = ScriptedExpert()
    policy = NoisyPolicy(expert, noise=0.5, suction_flip=1.0)
    policy.seed(7)
    assert 0.0 <= policy.level <= 0.5
    action, _ = policy.predict(obs)
    label = expert.predict(obs)[0]
    np.testing.assert_array_equal(policy.label, label)
    assert env.action_space.contains(action) and not np.allclose(action[:4], label[:4])
    assert action[4] == -label[4]  # flipped with probability 1
    policy.seed(7)
    np.testing.assert_array_equal(policy.predict(obs)[0], action)  # the seed fixes the noise
    for bad in (-0.1, float("nan")):
        with pytest.raises(ValueError, match="noise must be a finite number >= 0"):
            NoisyPolicy(expert, bad)
    with pytest.raises(ValueError, match=r"suction_flip must be a probability in \[0, 1\], got 2"):
        NoisyPolicy(expert, 0.1, 2)


def test_noisy_recording_stores_executed_actions_and_labels(noisy, env):
    rec, episodes = noisy
    assert rec.episodes == 2
    expert = ScriptedExpert()
    for ep in episodes:
        labels = ep.infos["expert_action"]
        assert labels.shape == (len(ep) + 1, 5) and np.isnan(labels[0]).all()
        # Row t+1 is the expert's action at o_t; the executed a_t differs from it by the noise.
        obs_t = {k: v[:-1] for k, v in ep.observations.items()}
        np.testing.assert_allclose(expert.predict(obs_t)[0], labels[1:], atol=1e-6)
        assert np.abs(ep.actions[:, :4] - labels[1:, :4]).max() > 0.05
    tr = to_transitions(episodes)
    np.testing.assert_array_equal(demo_labels(tr), np.concatenate([ep.infos["expert_action"][1:] for ep in episodes]))
    plain = to_transitions(load_demos(Path(rec.path)))  # the same file: labels, not executed actions
    assert not np.array_equal(demo_labels(plain), plain["action"])


def test_noisy_demos_fill_the_buffer_with_executed_actions(noisy, env):
    from stable_baselines3 import SAC

    model = SAC("MultiInputPolicy", env, buffer_size=2000, device="cpu", seed=0)
    n = fill_replay_buffer(model, noisy[1])
    np.testing.assert_array_equal(model.replay_buffer.actions[:n, 0], to_transitions(noisy[1])["action"])


def test_pretrain_on_labels_sets_a_small_exploration_std(noisy, env):
    from stable_baselines3 import SAC

    model = SAC("MultiInputPolicy", env, device="cpu", seed=0, buffer_size=10)
    tr = to_transitions(noisy[1])
    obs_t, _ = model.policy.obs_to_tensor(tr["observation"])

    def mean_std() -> float:
        with torch.no_grad():
            return float(model.actor.get_action_dist_params(obs_t)[1].exp().mean())

    assert mean_std() > 0.5  # an untrained SAC actor explores with std about 1
    pretrain_policy(model, noisy[1], epochs=20, batch_size=64, learning_rate=3e-3, exploration_std=0.1)
    assert mean_std() < 0.3
    with pytest.raises(ValueError, match="exploration_std must be > 0 or None"):
        pretrain_policy(model, noisy[1], epochs=1, exploration_std=0.0)


# -- the attempts as Ray tasks ------------------------------------------------------------------
def _episode_arrays(episode) -> dict[str, np.ndarray]:
    arrays = {"actions": episode.actions, "rewards": episode.rewards, "terminations": episode.terminations,
              "truncations": episode.truncations}
    arrays.update({f"observations/{k}": v for k, v in episode.observations.items()})
    arrays.update({f"infos/{k}": v for k, v in episode.infos.items()})
    return arrays


def test_recording_on_ray_writes_the_serial_dataset(tmp_path, capsys):
    pytest.importorskip("ray")
    # DART noise 0.6 on the top layer: some attempts fail, so a second batch of attempts is needed.
    settings = {"env_kwargs": {"start_layers": MAX_LAYERS}, "seed": 0, "noise": 0.6}
    serial = record_demos(3, path_or_id=tmp_path / "serial", progress=False, max_attempts=12, **settings)
    assert serial.attempts > serial.episodes == 3, "the setting should include a failed attempt"
    on_ray = record_from_argv(["--episodes", "3", "--output", str(tmp_path / "ray"), "--env-kwargs",
                               f"start_layers:{MAX_LAYERS}", "--noise", "0.6", "--max-attempts", "12",
                               "--ray-address", "local:2", "--no-progress"])
    assert f"seeds 0..{serial.attempts - 1}" in capsys.readouterr().out
    assert (on_ray.episodes, on_ray.attempts, on_ray.successes, on_ray.seeds, on_ray.transitions) == (
        serial.episodes, serial.attempts, serial.successes, serial.seeds, serial.transitions)
    assert episode_seeds(tmp_path / "ray") == episode_seeds(tmp_path / "serial") == serial.seeds
    expected, got = load_demos(tmp_path / "serial"), load_demos(tmp_path / "ray")
    assert [ep.id for ep in got] == [ep.id for ep in expected] == [0, 1, 2]
    for a, b in zip(expected, got, strict=True):
        arrays_a, arrays_b = _episode_arrays(a), _episode_arrays(b)
        assert sorted(arrays_a) == sorted(arrays_b) and "infos/expert_action" in arrays_a
        for key, value in arrays_a.items():
            np.testing.assert_array_equal(arrays_b[key], value, err_msg=key)
    # The dataset's description (seeds, attempts, successes) is the serial one's too.
    meta = [json.loads((tmp_path / name / "data" / "metadata.json").read_text()) for name in ("serial", "ray")]
    assert meta[0]["description"] == meta[1]["description"]


def test_expert_settings_reach_the_recording_expert(tmp_path):
    # Joint mode from layer 0: the grasp heading of the default expert and of the continuous one differ there.
    continuous = ExpertSettings(grasp="continuous")
    settings = {"env_kwargs": {"action_mode": "joint", "start_layers": 0, "steps_per_block": 30},
                "only_success": False, "progress": False, "seed": 5}
    rec = record_demos(2, path_or_id=tmp_path / "serial", expert_settings=continuous, **settings)
    env = gym.make("JengaTower-v0", **settings["env_kwargs"])
    try:
        chosen, default = ScriptedExpert.for_env(env, continuous), ScriptedExpert.for_env(env)
    finally:
        env.close()
    differ = 0.0
    for ep in load_demos(tmp_path / "serial"):
        obs_t = {k: v[:-1] for k, v in ep.observations.items()}
        np.testing.assert_array_equal(ep.actions, chosen.predict(obs_t)[0])
        differ = max(differ, float(np.abs(ep.actions - default.predict(obs_t)[0]).max()))
    assert differ > 0.1
    with pytest.raises(ValueError, match="expert_settings configure the scripted expert: give them without a policy"):
        record_demos(1, path_or_id=tmp_path / "x", policy=chosen, expert_settings=continuous, progress=False)
    with pytest.raises(TypeError, match="expert_settings must be ExpertSettings or None, got dict"):
        record_demos(1, path_or_id=tmp_path / "x", expert_settings={"grasp": "continuous"}, progress=False)
    # On Ray: the workers' expert has the settings too.
    pytest.importorskip("ray")
    again = record_demos(2, path_or_id=tmp_path / "ray", ray_address="local:1", expert_settings=continuous,
                         **settings)
    assert (again.transitions, again.seeds) == (rec.transitions, rec.seeds)
    for a, b in zip(load_demos(tmp_path / "serial"), load_demos(tmp_path / "ray"), strict=True):
        np.testing.assert_array_equal(a.actions, b.actions)


# -- DAgger: the learner acts, the expert labels ----------------------------------------------------
@pytest.fixture(scope="module")
def learner_file(tmp_path_factory, env):
    """An untrained SAC actor: it acts unlike the expert, which makes the labels tell."""
    from stable_baselines3 import SAC

    path = tmp_path_factory.mktemp("learner") / "learner.zip"
    SAC("MultiInputPolicy", env, buffer_size=10, device="cpu", seed=3).save(path)
    return path


def test_dagger_executes_the_learners_actions_and_labels_the_experts(learner_file, tmp_path):
    from agents.policies import load_policy

    settings = {"env_kwargs": {"start_layers": MAX_LAYERS, "steps_per_block": 30}, "only_success": False,
                "progress": False, "learner": learner_file}
    rec = record_demos(2, path_or_id=tmp_path / "dagger", seed=4, **settings)
    assert rec.episodes == 2
    env = gym.make("JengaTower-v0", **settings["env_kwargs"])
    try:
        learner, expert = load_policy(str(learner_file), env), ScriptedExpert.for_env(env)
    finally:
        env.close()
    for ep in load_demos(tmp_path / "dagger"):
        obs_t = {k: v[:-1] for k, v in ep.observations.items()}
        np.testing.assert_allclose(ep.actions, learner.predict(obs_t, deterministic=True)[0], atol=1e-6)
        np.testing.assert_allclose(ep.infos["expert_action"][1:], expert.predict(obs_t)[0], atol=1e-6)
        assert np.abs(ep.actions - ep.infos["expert_action"][1:]).max() > 0.1  # they disagree
    # On Ray: the same dataset, the learner loaded in the workers.
    pytest.importorskip("ray")
    again = record_demos(2, path_or_id=tmp_path / "ray", seed=4, ray_address="local:1", **settings)
    assert (again.transitions, again.seeds) == (rec.transitions, rec.seeds)
    for a, b in zip(load_demos(tmp_path / "dagger"), load_demos(tmp_path / "ray"), strict=True):
        np.testing.assert_array_equal(a.actions, b.actions)
        np.testing.assert_array_equal(a.infos["expert_action"], b.infos["expert_action"])


def test_dagger_hands_a_stall_to_the_expert_until_the_next_placement(learner_file, tmp_path):
    from agents.recording import LearnerActs

    settings = {"env_kwargs": {"start_layers": MAX_LAYERS, "steps_per_block": 30}, "only_success": False,
                "progress": False, "learner": learner_file}
    plain = load_demos(record_demos(1, path_or_id=tmp_path / "plain", seed=4, **settings).path)[0]
    (ep,) = load_demos(record_demos(1, path_or_id=tmp_path / "takeover", seed=4, takeover_after=5, **settings).path)
    labels = ep.infos["expert_action"][1:]
    np.testing.assert_array_equal(ep.actions[:5], plain.actions[:5])  # the learner's first five steps
    assert not np.all(ep.actions[:5] == labels[:5], axis=-1).any()
    np.testing.assert_array_equal(ep.actions[5:], labels[5:])  # then the expert's, no block placed
    with pytest.raises(ValueError, match=r"takeover_after must be an int >= 0 \(0: never\), got -1"):
        LearnerActs(None, None, takeover_after=-1)
    with pytest.raises(ValueError, match=r"takeover_after \(5\) is for a learner \(DAgger\)"):
        record_demos(1, path_or_id=tmp_path / "no_learner", progress=False, takeover_after=5)


def test_dagger_refuses_noise_and_a_missing_model(learner_file, tmp_path, capsys):
    with pytest.raises(ValueError, match=r"a learner \(DAgger\) acts as it is: give no noise \(0.3\)"):
        record_demos(1, path_or_id=tmp_path / "a", progress=False, learner=learner_file, noise=0.3)
    with pytest.raises(SystemExit) as exit_info:
        record_from_argv(["--episodes", "1", "--output", str(tmp_path / "b"), "--learner", str(tmp_path / "no.zip")])
    assert exit_info.value.code == 2 and "no.zip" in capsys.readouterr().err


def test_a_kill_by_pid_stops_a_recording_as_ctrl_c_does(tmp_path):
    # A stopped sweep SIGTERMs its recording: the recorder must then end through its own handlers (which shut
    # a Ray runtime down), with nothing written, not die where it stands.
    import signal
    import subprocess
    import sys

    out = tmp_path / "demos"
    child = subprocess.Popen([sys.executable, "-m", "agents.demos", "--episodes", "200", "--output", str(out)],
                             cwd=Path(__file__).resolve().parent.parent, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
    seen = ""
    while "%" not in seen:  # the progress bar: the recording has started
        char = child.stderr.read(1)
        assert char, f"the recorder ended before recording: {seen[-2000:]}"
        seen += char
    child.send_signal(signal.SIGTERM)
    err = seen + child.communicate(timeout=60)[1]
    assert child.returncode == 130, err[-2000:]
    assert "interrupted: nothing was written" in err and not out.exists()
