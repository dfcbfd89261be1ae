"""One evaluation for every policy: agents.evaluate (and the policy loading of agents.policies)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from dataclasses import asdict
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

import jenga_gym  # noqa: F401
from agents.evaluate import episode_options, evaluate, summarize, wilson_interval, write_outputs
from agents.policies import RandomPolicy, algo_of_model, load_model, load_policy
from jenga_gym.success import CRITERIA

torch.set_num_threads(1)
REPO = Path(__file__).resolve().parent.parent
MAX_LAYERS = 17  # of the single-block task
EPISODES = 3


# -- Wilson score interval ---------------------------------------------------------------------------
def _wilson_reference(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The textbook closed form (Wilson 1927; Newcombe 1998, method 3), written independently:
    (2np + z^2 -+ z sqrt(z^2 + 4np(1-p))) / (2(n + z^2))."""
    p = k / n
    root = z * math.sqrt(z * z + 4 * n * p * (1 - p))
    return ((2 * n * p + z * z - root) / (2 * (n + z * z)), (2 * n * p + z * z + root) / (2 * (n + z * z)))


@pytest.mark.parametrize("k, n, expected", [
    # Published 95% Wilson intervals (z = 1.96), to 4 decimals.
    (0, 10, (0.0, 0.2775)),
    (10, 10, (0.7225, 1.0)),
    (5, 10, (0.2366, 0.7634)),
    (1, 10, (0.0179, 0.4042)),
    (81, 263, (0.2553, 0.3662)),  # Newcombe (1998), table I example
])
def test_wilson_interval_known_values(k, n, expected):
    lo, hi = wilson_interval(k, n)
    assert (lo, hi) == pytest.approx(expected, abs=1e-4)
    assert (lo, hi) == pytest.approx(_wilson_reference(k, n), abs=1e-12)
    assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_wilson_interval_edges():
    assert wilson_interval(0, 0) == (0.0, 1.0)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi < 1.0
    lo, hi = wilson_interval(10, 10)
    assert hi == 1.0 and lo > 0.0
    # Wider with a larger z, narrower with more trials.
    assert wilson_interval(5, 10, z=2.576)[0] < wilson_interval(5, 10)[0]
    def width(k: int, n: int) -> float:
        lo, hi = wilson_interval(k, n)
        return hi - lo

    assert width(50, 100) < width(5, 10)


# -- evaluate / summarize / write_outputs ---------------------------------------------------------------
@pytest.fixture(scope="module")
def results():
    return evaluate(["scripted", "random"], episodes=EPISODES, progress=False)


def test_episode_options_spread_layers():
    env = gym.make("JengaTower-v0")
    try:
        assert env.unwrapped.max_start_layers == MAX_LAYERS
        assert [episode_options(env, {}, i) for i in (0, 5, 17, 18, 40)] == [
            {"start_layers": i % (MAX_LAYERS + 1)} for i in (0, 5, 17, 18, 40)]
        assert episode_options(env, {"start_layers": "random"}, 3) == {"start_layers": 3}
        assert episode_options(env, {"start_layers": 4}, 3) is None  # the environment's own fixed layer
    finally:
        env.close()


def test_same_seeds_and_layers_for_every_policy(results):
    assert list(results) == ["scripted", "random"]
    for name, episodes in results.items():
        assert len(episodes) == EPISODES
        assert [e.policy for e in episodes] == [name] * EPISODES
        assert [e.seed for e in episodes] == list(range(EPISODES))
        assert [e.start_layers for e in episodes] == [i % (MAX_LAYERS + 1) for i in range(EPISODES)]
        assert all(e.blocks_to_place == 1 for e in episodes)


def test_scripted_places_every_block_random_none(results):
    scripted, random = results["scripted"], results["random"]
    assert [e.blocks_placed for e in scripted] == [1] * EPISODES
    assert all(e.success and not e.collapsed for e in scripted)
    assert all(len(e.errors) == 1 for e in scripted)
    assert [e.blocks_placed for e in random] == [0] * EPISODES
    assert not any(e.success for e in random)
    assert all(e.errors == [] for e in random)
    # Random runs to the time limit; the expert finishes well before it.
    assert all(e.steps == 200 for e in random)
    assert all(0 < e.steps < 200 for e in scripted)


def test_an_unplaced_block_is_recorded_where_it_was_left(results):
    assert all(e.unplaced is None for e in results["scripted"])
    env = gym.make("JengaTower-v0")
    try:
        for e in results["random"]:
            _, info = env.reset(seed=e.seed, options={"start_layers": e.start_layers})
            assert e.unplaced["start_xy"] == info["block_xy_error"]  # the feeder's block, as it came up
            assert set(e.unplaced) == {"xy", "z", "yaw", "start_xy", "held"}
            assert e.unplaced["xy"] > CRITERIA.xy_tolerance and isinstance(e.unplaced["held"], bool)
    finally:
        env.close()
    summary = summarize(results)
    assert summary["scripted"]["unplaced_blocks"] == 0 and summary["scripted"]["unplaced_end_xy_mm"] is None
    s, random = summary["random"], results["random"]
    assert s["unplaced_blocks"] == EPISODES
    assert s["unplaced_start_xy_mm"] == pytest.approx(1000 * np.median([e.unplaced["start_xy"] for e in random]))
    assert s["unplaced_end_xy_mm"] == pytest.approx(1000 * np.median([e.unplaced["xy"] for e in random]))
    assert s["unplaced_held_at_end"] == pytest.approx(np.mean([e.unplaced["held"] for e in random]))


def test_summary_consistent_with_episodes(results):
    summary = summarize(results)
    assert list(summary) == ["scripted", "random"]
    for name, episodes in results.items():
        s = summary[name]
        placed = sum(e.blocks_placed for e in episodes)
        assert s["episodes"] == EPISODES
        assert s["blocks_attempted"] == EPISODES
        assert s["blocks_placed"] == placed
        assert s["block_success"] == pytest.approx(placed / EPISODES)
        lo, hi = s["block_success_ci95"]
        assert (lo, hi) == pytest.approx(wilson_interval(placed, EPISODES))
        assert lo <= s["block_success"] <= hi
        assert s["episode_success"] == pytest.approx(np.mean([e.success for e in episodes]))
        assert s["collapse_rate"] == pytest.approx(np.mean([e.collapsed for e in episodes]))
        assert s["start_layers"] == [0, 1, 2]
        # Single blocks on layers 0..2 never complete the tower.
        assert s["tower_episodes"] == 0 and s["tower_success"] is None and s["tower_success_ci95"] is None
        assert s["wall_seconds"] == pytest.approx(sum(e.wall_time for e in episodes))
    s = summary["scripted"]
    assert s["block_success"] == 1.0 and s["block_success_ci95"][1] == 1.0
    errors = [err for e in results["scripted"] for err in e.errors]
    assert s["xy_error_mm"] == pytest.approx(1000 * np.mean([err["xy"] for err in errors]))
    assert s["z_error_mm"] == pytest.approx(1000 * np.mean([abs(err["z"]) for err in errors]))
    assert s["yaw_error_deg"] == pytest.approx(math.degrees(np.mean([err["yaw"] for err in errors])))
    # Placed blocks are within the success tolerances (5 mm, 3 mm, 5 deg), so their means are too.
    assert 0 <= s["xy_error_mm"] < 1000 * CRITERIA.xy_tolerance
    assert 0 <= s["z_error_mm"] < 1000 * CRITERIA.z_tolerance
    assert 0 <= s["yaw_error_deg"] < math.degrees(CRITERIA.yaw_tolerance)
    assert s["steps_per_block"] == pytest.approx(sum(e.steps for e in results["scripted"]) / EPISODES)
    assert s["sim_seconds_per_block"] == pytest.approx(sum(e.sim_time for e in results["scripted"]) / EPISODES)
    r = summary["random"]
    assert r["block_success"] == 0.0 and r["block_success_ci95"][0] == 0.0
    assert r["xy_error_mm"] is None and r["steps_per_block"] is None and r["sim_seconds_per_block"] is None


def test_write_outputs(results, tmp_path):
    summary = summarize(results)
    settings = {"env": "JengaTower-v0", "env_kwargs": {}, "episodes": EPISODES, "seed": 0}
    out = tmp_path / "nested" / "eval"
    paths = write_outputs(summary, results, out, settings)
    assert [p.name for p in paths] == ["results.json", "results.md", "success.png"]
    assert all(p.is_file() for p in paths)
    assert sorted(os.listdir(out)) == ["results.json", "results.md", "success.png"]  # no temporary left

    data = json.loads((out / "results.json").read_text())
    assert data["settings"] == settings
    assert data["summary"] == json.loads(json.dumps(summary))
    assert list(data["episodes"]) == ["scripted", "random"]
    for name, episodes in results.items():
        assert data["episodes"][name] == [json.loads(json.dumps(asdict(e))) for e in episodes]
        assert [e["seed"] for e in data["episodes"][name]] == list(range(EPISODES))

    md = (out / "results.md").read_text()
    rows = [line for line in md.splitlines() if line.startswith("| ") and "policy" not in line]
    assert [row.split("|")[1].strip() for row in rows] == ["scripted", "random"]
    assert "| scripted | 3/3 | 100.0% [" in md and "| random | 0/3 | 0.0% [" in md
    assert json.dumps(settings) in md

    png = (out / "success.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    from PIL import Image

    with Image.open(out / "success.png") as image:
        image.verify()
    with Image.open(out / "success.png") as image:
        assert image.format == "PNG" and image.size[0] > 100 and image.size[1] > 100


def test_parallel_workers_give_the_same_episodes(results):
    parallel = evaluate(["scripted", "random"], episodes=EPISODES, n_envs=2, progress=False)

    def comparable(r):
        d = asdict(r)
        d.pop("wall_time")
        return d

    assert list(parallel) == list(results)
    for name in results:
        assert [comparable(r) for r in parallel[name]] == [comparable(r) for r in results[name]]


def test_evaluate_argument_checks():
    with pytest.raises(ValueError, match="episodes"):
        evaluate(["scripted"], episodes=0, progress=False)
    with pytest.raises(ValueError, match="n_envs"):
        evaluate(["scripted"], episodes=1, n_envs=0, progress=False)
    with pytest.raises(FileNotFoundError, match="nonexistent.zip"):
        evaluate(["scripted", "nonexistent.zip"], episodes=1, progress=False)
    with pytest.raises(ValueError, match=r"n_envs \(2\) and ray_address \('local'\) are exclusive"):
        evaluate(["scripted"], episodes=1, n_envs=2, ray_address="local", progress=False)


def test_fixed_start_layers_are_kept():
    res = evaluate(["scripted"], env_kwargs={"start_layers": MAX_LAYERS}, episodes=2, seed=5, progress=False)
    expected = [(5, MAX_LAYERS, True), (6, MAX_LAYERS, True)]
    assert [(e.seed, e.start_layers, e.success) for e in res["scripted"]] == expected


# -- episodes as Ray tasks -------------------------------------------------------------------------
TOP = {"start_layers": MAX_LAYERS}  # single blocks on the top layer: short episodes
WALL_KEYS = {"wall_seconds"}  # the summary's only wall-clock figure; every other number must match


@pytest.fixture(scope="module")
def local_ray():
    """One local runtime of 2 CPUs for these tests: evaluate (and ray_map) use a running one as it is."""
    ray = pytest.importorskip("ray")
    from agents.distributed import ray_runtime

    # The workers cannot import this test module (it is not installed): its functions go by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    with ray_runtime("local:2"):
        yield
    assert not ray.is_initialized()


@pytest.fixture(scope="module")
def serial_top():
    return evaluate(["scripted", "random"], TOP, episodes=4, seed=3, progress=False)


def _comparable(results: dict[str, list]) -> dict[str, list[dict]]:
    """Every field of every episode but its wall time."""
    return {name: [{k: v for k, v in asdict(e).items() if k != "wall_time"} for e in episodes]
            for name, episodes in results.items()}


def test_ray_evaluation_writes_the_summary_of_the_local_one(local_ray, tmp_path, capsys):
    from agents.evaluate import main

    argv = ["--policy", "scripted", "--policy", "random", "--episodes", "3", "--seed", "7", "--env-kwargs",
            f"start_layers:{MAX_LAYERS}", "--no-progress", "--output"]
    assert main([*argv, str(tmp_path / "local")]) == 0
    assert main([*argv, str(tmp_path / "ray"), "--ray-address", "local:2"]) == 0
    local, on_ray = (json.loads((tmp_path / name / "results.json").read_text()) for name in ("local", "ray"))
    assert on_ray["settings"]["ray_address"] == "local:2" and "ray_address" not in local["settings"]
    assert list(on_ray["summary"]) == list(local["summary"]) == ["scripted", "random"]
    for name, row in local["summary"].items():
        ray_row = on_ray["summary"][name]
        assert set(ray_row) == set(row) and WALL_KEYS <= set(row)  # the same keys, the wall time among them
        assert {k: v for k, v in ray_row.items() if k not in WALL_KEYS} == \
            {k: v for k, v in row.items() if k not in WALL_KEYS}
    assert local["summary"]["scripted"]["blocks_placed"] == 3 and local["summary"]["random"]["blocks_placed"] == 0
    for name in local["episodes"]:
        assert [{k: v for k, v in e.items() if k != "wall_time"} for e in on_ray["episodes"][name]] == \
            [{k: v for k, v in e.items() if k != "wall_time"} for e in local["episodes"][name]]
    assert [e["seed"] for e in on_ray["episodes"]["random"]] == [7, 8, 9]


def _busy_ray_workers() -> list[int]:
    """PIDs of this process's Ray workers that are running a task (Ray titles them after the task's function)."""
    me, found = str(os.getpid()), []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            title = (proc / "cmdline").read_bytes().split(b"\0")[0]
            ancestor = proc.name
            for _ in range(4):  # worker -> raylet -> this process (the runtime is started here)
                ancestor = (Path("/proc") / ancestor / "stat").read_text().rsplit(")", 1)[1].split()[1]
                if ancestor == me:
                    break
        except OSError:
            continue
        if title == b"ray::_run_in_worker" and ancestor == me:
            found.append(int(proc.name))
    return found


def test_an_episode_whose_worker_dies_is_run_again_and_none_is_lost(local_ray, serial_top):
    import signal
    import threading
    import time

    killed: list[int] = []
    stop = threading.Event()

    def kill_one_busy_worker() -> None:
        while not stop.is_set() and not killed:
            busy = _busy_ray_workers()
            if busy:
                os.kill(busy[0], signal.SIGKILL)  # a worker of the runtime this test started
                killed.append(busy[0])
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one_busy_worker, daemon=True)
    killer.start()
    try:
        on_ray = evaluate(["scripted", "random"], TOP, episodes=4, seed=3, progress=False, ray_address="local:2")
    finally:
        stop.set()
        killer.join()
    assert killed, "no Ray worker was seen running an episode"
    assert _comparable(on_ray) == _comparable(serial_top)


def _episode_in_worker(task: tuple) -> tuple[int, int, int]:
    """An evaluation episode in a Ray worker, and which process and environment object ran it."""
    from agents import evaluate as module

    result = module._worker_episode(task)
    return os.getpid(), id(module._WORKER.entries["env"]), result.seed


def test_a_ray_worker_keeps_its_environment_across_episodes(local_ray):
    from agents.distributed import ray_map
    from agents.evaluate import _policy_source

    tasks = [("scripted", _policy_source("scripted"), None, "JengaTower-v0", TOP, seed, i)
             for i, seed in enumerate(range(6))]
    ran = ray_map(_episode_in_worker, tasks, "local:2", progress=False)
    assert [seed for _, _, seed in ran] == list(range(6))
    envs_of: dict[int, set[int]] = {}
    for pid, env, _ in ran:
        envs_of.setdefault(pid, set()).add(env)
    assert all(len(envs) == 1 for envs in envs_of.values()), envs_of  # one environment per worker process
    assert len(envs_of) < len(ran)  # and some worker ran more than one episode with it


def test_ray_worker_loads_a_model_by_its_absolute_path(tmp_path, monkeypatch):
    from agents.evaluate import _policy_source

    monkeypatch.chdir(tmp_path)
    assert _policy_source("models/x.zip") == str(tmp_path / "models" / "x.zip")
    assert (_policy_source("scripted"), _policy_source("random")) == ("scripted", "random")


# -- the command line ------------------------------------------------------------------------------
def _cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "agents.evaluate", *args], cwd=REPO, capture_output=True,
                          text=True, timeout=timeout)


def test_cli_prints_table_and_writes_outputs(tmp_path):
    out = tmp_path / "eval"
    proc = _cli("--policy", "scripted", "--episodes", "2", "--output", str(out), "--no-progress")
    assert proc.returncode == 0, proc.stderr
    assert "scripted" in proc.stdout and "2/2" in proc.stdout and "per-block success" in proc.stdout
    assert "seeds 0..1" in proc.stdout
    for name in ("results.json", "results.md", "success.png"):
        assert (out / name).is_file()
        assert f"wrote {out / name}" in proc.stdout
    data = json.loads((out / "results.json").read_text())
    assert data["settings"]["episodes"] == 2
    assert [e["seed"] for e in data["episodes"]["scripted"]] == [0, 1]
    assert data["summary"]["scripted"]["blocks_placed"] == 2


@pytest.fixture(scope="module")
def corrupt_zip(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("corrupt") / "model.zip"
    path.write_bytes(np.random.default_rng(0).bytes(2048))
    return path


@pytest.mark.parametrize("args, message", [
    (["--episodes", "0"], "--episodes must be >= 1"),
    (["--n-envs", "0"], "--n-envs must be >= 1"),
    (["--video", "x.avi"], "--video must end in .gif or .mp4"),
    (["--video", "x.gif", "--frame-every", "0"], "--frame-every must be >= 1, got 0"),
    (["--env-kwargs", "badentry"], "key:value"),
    (["--algo", "a2c"], "--algo"),
    (["--n-envs", "2", "--ray-address", "local"], "--n-envs and --ray-address are mutually exclusive"),
    (["--n-envs", "1", "--ray-address", "local:2"], "--n-envs and --ray-address are mutually exclusive"),
    (["--ray-address", "nowhere"], "--ray-address 'nowhere'"),
])
def test_cli_bad_flags(args, message):
    proc = _cli("--policy", "scripted", "--no-progress", *args)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr
    assert "usage:" in proc.stderr


def test_cli_policy_required():
    proc = _cli("--episodes", "1")
    assert proc.returncode == 2 and "--policy" in proc.stderr


def test_cli_missing_model(tmp_path):
    proc = _cli("--policy", str(tmp_path / "nonexistent.zip"), "--episodes", "1", "--no-progress")
    assert proc.returncode == 2
    assert "nonexistent.zip" in proc.stderr and "exist" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_cli_corrupt_model(corrupt_zip):
    proc = _cli("--policy", str(corrupt_zip), "--episodes", "1", "--no-progress")
    assert proc.returncode == 2
    assert "error:" in proc.stderr and str(corrupt_zip) in proc.stderr
    assert "not a readable Stable-Baselines3 model" in proc.stderr
    assert "Traceback" not in proc.stderr
    # The same with the algorithm given (SB3's own loader then meets the bad file).
    proc = _cli("--policy", str(corrupt_zip), "--algo", "sac", "--episodes", "1", "--no-progress")
    assert proc.returncode == 2
    assert str(corrupt_zip) in proc.stderr and "Traceback" not in proc.stderr


def test_cli_model_of_other_spaces(joint_sac):
    proc = _cli("--policy", str(joint_sac), "--episodes", "1", "--no-progress")
    assert proc.returncode == 2
    assert "Box(6,)" in proc.stderr and "Box(5,)" in proc.stderr and "Traceback" not in proc.stderr


# -- saved models, algo_of_model, RandomPolicy -------------------------------------------------------
def _save_untrained(algo: str, path: Path, action_mode: str = "cartesian") -> Path:
    from sb3_contrib import TQC
    from stable_baselines3 import DDPG, PPO, SAC, TD3

    cls = {"sac": SAC, "td3": TD3, "ddpg": DDPG, "ppo": PPO, "tqc": TQC}[algo]
    env = gym.make("JengaTower-v0", action_mode=action_mode)
    kwargs = {"n_steps": 8, "batch_size": 8} if algo == "ppo" else {"buffer_size": 10}
    model = cls("MultiInputPolicy", env, policy_kwargs={"net_arch": [8]}, device="cpu", seed=0, **kwargs)
    model.save(path)
    env.close()
    return path


@pytest.fixture(scope="module")
def joint_sac(tmp_path_factory) -> Path:
    return _save_untrained("sac", tmp_path_factory.mktemp("models") / "joint_sac.zip", action_mode="joint")


@pytest.fixture(scope="module")
def cartesian_env():
    env = gym.make("JengaTower-v0")
    yield env
    env.close()


def test_model_of_other_spaces_is_refused(joint_sac, cartesian_env):
    with pytest.raises(ValueError) as info:
        load_policy(str(joint_sac), cartesian_env)
    message = str(info.value)
    assert str(joint_sac) in message
    assert "Box(6,)" in message and "Box(5,)" in message  # the model's action space and the env's
    assert "action_mode" in message
    with pytest.raises(ValueError, match=r"Box\(6,\)"):
        evaluate([str(joint_sac)], episodes=1, progress=False)
    # Its own spaces load fine.
    joint = gym.make("JengaTower-v0", action_mode="joint")
    try:
        policy = load_policy(str(joint_sac), joint)
        action, _ = policy.predict(joint.reset(seed=0)[0], deterministic=True)
        assert np.shape(action) == (6,)
    finally:
        joint.close()


@pytest.mark.parametrize("algo", ["sac", "td3", "tqc", "ppo", "ddpg"])
def test_algo_of_model_reads_the_file(algo, tmp_path, cartesian_env):
    path = _save_untrained(algo, tmp_path / f"{algo}_model.zip")
    assert algo_of_model(path) == algo
    assert algo_of_model(str(path)) == algo
    # load_policy accepts the path without .zip too, and reads the algorithm itself.
    torch.set_num_threads(2)
    policy = load_policy(str(tmp_path / f"{algo}_model"), cartesian_env)
    assert type(policy).__name__.lower() == algo
    assert torch.get_num_threads() == 1  # acting runs on one thread, as training does
    with pytest.raises(ValueError, match="algo must be one of"):
        load_model(path, algo="a2c")


def test_algo_of_model_errors(tmp_path, corrupt_zip, cartesian_env):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        algo_of_model(tmp_path / "missing.zip")
    with pytest.raises(ValueError, match="not a readable Stable-Baselines3 model"):
        algo_of_model(corrupt_zip)
    import zipfile

    odd = tmp_path / "odd.zip"
    with zipfile.ZipFile(odd, "w") as archive:
        archive.writestr("data", json.dumps({"policy_class": {"__module__": "somewhere.else"}}))
    with pytest.raises(ValueError, match="pass --algo"):
        algo_of_model(odd)
    with pytest.raises(FileNotFoundError, match="neither 'scripted', 'random' nor"):
        load_policy(str(tmp_path / "nothing"), cartesian_env)


def test_random_policy_is_seeded(cartesian_env):
    obs, _ = cartesian_env.reset(seed=0)

    def actions(seed, n=5):
        policy = RandomPolicy(cartesian_env.action_space, seed)
        return np.stack([policy.predict(obs)[0] for _ in range(n)])

    a, b, c = actions(3), actions(3), actions(4)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    assert a.shape == (5, 5) and a.dtype == np.float32
    assert cartesian_env.action_space.contains(a[0])
    assert np.all(a >= -1) and np.all(a <= 1)
    # A batch of observations gets a batch of actions.
    batch = {k: np.stack([v, v, v]) for k, v in obs.items()}
    action, state = RandomPolicy(cartesian_env.action_space, 0).predict(batch)
    assert action.shape == (3, 5) and state is None

