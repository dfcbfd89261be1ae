"""agents.sweep: argument checks, skip/resume/restart of runs, demonstrations shared, the summary across seeds.

The fan-out is tested with a stand-in for train.py (written by the test: the real parser, writing the
files a run writes, with numbers it derives from the seed, and choosing the run folder as train.py's
``--run-id`` does: a folder without ``config.yml`` is reused, one with it refused); the summary on run
folders the test writes itself; one tiny sweep end to end with the real train.py.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from agents import sweep
from agents.runs import write_evaluations
from agents.stats import seed_curve_band
from agents.sweep import (
    SweepError,
    collect_runs,
    main,
    plan_sweep,
    run_folder,
    run_state,
    run_sweep,
    summarize_sweep,
)
from agents.training import build_parser as train_parser

ENV = "JengaTower-v0"
REPS = 300  # bootstrap resamples: enough for the checks, quick

_FAKE_TRAIN = r'''
"""Stand-in for train.py: its parser, the files of a run, numbers from the seed."""
import json, sys
from pathlib import Path

import numpy as np
import yaml

from agents.training import build_parser, load_hyperparams

behaviour_file = Path(__file__).with_name("behaviour.json")
behaviour = json.loads(behaviour_file.read_text()) if behaviour_file.exists() else {}
parser = build_parser()
args = parser.parse_args()
if args.resume:
    run = Path(args.resume)
    config = yaml.safe_load((run / "config.yml").read_text())
else:
    run = Path(args.log_folder) / args.algo / f"{args.env}_{args.run_id}"
    if (run / "config.yml").exists():
        sys.exit(f"{run} exists")
    run.mkdir(parents=True, exist_ok=True)
    hp = load_hyperparams(args.algo, args.env, args.hyperparams)
    config = {"algo": args.algo, "env": args.env, "env_kwargs": {**hp.get("env_kwargs", {}), **args.env_kwargs},
              "hyperparams": hp, "n_timesteps": args.n_timesteps or hp["n_timesteps"], "n_envs": 1,
              "seed": args.seed, "demos": args.demos or hp.get("demos"), "command": " ".join(sys.argv)}
    (run / "config.yml").write_text(yaml.safe_dump(config, sort_keys=False))
seed, target = config["seed"], args.n_timesteps or config["n_timesteps"]
if seed in behaviour.get("crash_before_model", []):
    sys.exit(3)
if seed in behaviour.get("wait_for_sigterm", []):  # a long run: stops (and "saves") on SIGTERM, as train.py
    import signal, time

    def stop(*_):
        (run / "stopped_by_sigterm").write_text("saved")
        sys.exit(0)

    signal.signal(signal.SIGTERM, stop)
    (run / "running").write_text("")
    time.sleep(900)
    sys.exit(4)
progress = run / "progress.yml"
done = yaml.safe_load(progress.read_text())["num_timesteps"] if progress.exists() else 0
stop_at = behaviour.get("stop_at", {}).get(str(seed))
steps = stop_at if stop_at is not None and done < stop_at else target
(run / f"{config['env']}.zip").write_bytes(b"model")
progress.write_text(yaml.safe_dump({"num_timesteps": steps}))
(run / "timing.yml").write_text(yaml.safe_dump({"num_timesteps": steps, "wall_seconds_this_session": 1.5}))
timesteps = np.arange(0, steps + 1, args.eval_freq)
rate = lambda t: min(1.0, t / target) * (0.6 + 0.1 * seed)
successes = np.array([[1.0] * round(10 * rate(t)) + [0.0] * (10 - round(10 * rate(t))) for t in timesteps])
np.savez(open(run / "evaluations.npz", "wb"), timesteps=timesteps, successes=successes)
if steps >= target and args.final_eval_episodes > 0:
    (run / "comparison").mkdir(exist_ok=True)
    n = args.final_eval_episodes
    placed = round(n * (0.5 + 0.1 * seed))
    summary = {str(run / f"{config['env']}.zip"): {"episodes": n, "block_success": placed / n,
                                                    "block_success_ci95": [0.0, 1.0], "tower_episodes": 0,
                                                    "tower_success": None},
               "scripted": {"episodes": n, "block_success": 1.0, "tower_episodes": 0}}
    (run / "comparison" / "results.json").write_text(json.dumps({"summary": summary}))
print(f"fake training of seed {seed} to {steps}/{target}")
'''


@pytest.fixture
def tiny_conf(tmp_path) -> Path:
    conf = tmp_path / "tiny.yml"
    conf.write_text(yaml.safe_dump({ENV: {"n_timesteps": 1000, "policy": "MultiInputPolicy",
                                          "env_kwargs": {"blocks_per_episode": 1, "steps_per_block": 40},
                                          "policy_kwargs": {"net_arch": [32, 32]}}}))
    return conf


@pytest.fixture
def fake_train(tmp_path) -> list[str]:
    script = tmp_path / "fake_train.py"
    script.write_text(_FAKE_TRAIN)
    return [sys.executable, str(script)]


def _behave(fake_train: list[str], **behaviour) -> None:
    Path(fake_train[1]).with_name("behaviour.json").write_text(json.dumps(behaviour))


# -- arguments -------------------------------------------------------------------------------------
@pytest.mark.parametrize("argv, message", [
    (["--algo", "sac", "--seeds", "0", "1", "0"], "more than once: [0]"),
    (["--algo", "nope", "--seeds", "0"], "invalid choice: 'nope'"),
    (["--algo", "sac", "--algo", "sac", "--seeds", "0"], "--algo given twice"),
    (["--algo", "sac", "--seeds", "-1"], "must be >= 0"),
    (["--algo", "sac"], "at least one seed"),
    (["--seeds", "0"], "at least one --algo"),
    (["--algo", "sac", "--seeds", "0", "--seed", "3"], "--seed (given in full or abbreviated) is a flag the sweep"),
    (["--algo", "sac", "--seeds", "0", "--see", "3"], "--seed (given in full or abbreviated)"),
    (["--algo", "sac", "--seeds", "0", "--seed=3"], "--seed (given in full"),
    (["--algo", "sac", "--seeds", "0", "--log", "somewhere"], "-f/--log-folder (given in full"),
    (["--algo", "sac", "--seeds", "0", "--no-prog"], "--no-progress (given in full"),
    (["--algo", "sac", "--seeds", "0", "--resume", "x"], "--resume (given in full"),
    (["--algo", "sac", "--seeds", "0", "--run-id", "4"], "--run-id (given in full"),
    (["--algo", "sac", "--seeds", "0", "--demos", "nowhere"], "--demos 'nowhere' does not exist"),
    (["--algo", "sac", "--seeds", "0", "--eval-freq", "often"], "invalid int value: 'often'"),
    (["--algo", "sac", "--seeds", "0", "-conf", "missing.yml"], "missing.yml"),
    (["--algo", "sac", "--seeds", "0", "--ray-address", "nowhere"], "--ray-address 'nowhere'"),
])
def test_bad_arguments_are_refused_before_any_work(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "sweep"
    with pytest.raises(SystemExit) as exit_info:
        main([*argv, "-f", str(folder)])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err
    assert not folder.exists()


def test_train_flags_pass_through_to_every_run(tiny_conf, tmp_path, fake_train):
    argv = ["--algo", "sac", "-conf", str(tiny_conf), "--seeds", "3", "4", "-n", "300", "--env-kwargs",
            "steps_per_block:40", "start_layers:0", "-f", str(tmp_path / "s"), "--eval-freq", "100"]
    args, train_args = sweep.build_parser().parse_known_args(argv)
    assert args.seeds == [3, 4] and args.algo == ["sac"]
    assert train_args == ["-conf", str(tiny_conf), "-n", "300", "--env-kwargs", "steps_per_block:40",
                          "start_layers:0", "--eval-freq", "100"]
    runs, demos = plan_sweep(args.algo, args.seeds, args.log_folder, train_args, command=fake_train, cwd=tmp_path)
    assert demos == []
    assert [r.folder for r in runs] == [tmp_path / "s" / "sac" / f"{ENV}_4", tmp_path / "s" / "sac" / f"{ENV}_5"]
    command = runs[0].new_run_command()
    assert command[:2] == fake_train
    parsed = train_parser().parse_args(command[2:])  # what train.py receives, read by its own parser
    assert (parsed.algo, parsed.seed, parsed.n_timesteps, parsed.eval_freq) == ("sac", 3, 300, 100)
    assert parsed.env_kwargs == {"steps_per_block": 40, "start_layers": 0} and parsed.no_progress
    assert parsed.run_id == 4 and parsed.log_folder == str(tmp_path / "s")
    assert runs[0].target_steps == 300 and runs[0].num_cpus == 1


def test_the_default_train_command_is_this_checkouts_train_py(tmp_path):
    runs, _ = plan_sweep(["sac"], [4], tmp_path / "s", ["-n", "10"], cwd=tmp_path)
    command = runs[0].new_run_command()
    assert command[:2] == [sys.executable, str(Path(sweep.__file__).resolve().parent.parent / "train.py")]
    assert command[command.index("--run-id") + 1] == "5"


# -- skip, resume, restart -------------------------------------------------------------------------
def test_rerun_skips_finished_resumes_interrupted_restarts_unstarted(tiny_conf, tmp_path, fake_train):
    folder = tmp_path / "s"

    def sweep_once(seeds):
        runs, _ = plan_sweep(["sac"], seeds, folder, ["-conf", str(tiny_conf), "--eval-freq", "250",
                                                      "--final-eval-episodes", "20"], command=fake_train, cwd=tmp_path)
        return {r["seed"]: r for r in run_sweep(runs, [], progress=False)}

    # Seed 1 stops at 500 of 1000 steps (as an interrupted train.py does: model saved, no comparison);
    # seed 2 dies before its first checkpoint.
    _behave(fake_train, stop_at={"1": 500}, crash_before_model=[2])
    first = sweep_once([0, 1, 2])
    assert {s: (r["action"], r["state"]) for s, r in first.items()} == {
        0: ("started", "finished"), 1: ("started", "partial"), 2: ("started", "unstarted")}
    assert first[2]["returncode"] == 3
    assert run_state(run_folder(folder, "sac", ENV, 1), ENV, None, 20) == "partial"

    _behave(fake_train)
    second = sweep_once([0, 1, 2])
    assert {s: (r["action"], r["state"]) for s, r in second.items()} == {
        0: ("skipped", "finished"), 1: ("resumed", "finished"), 2: ("restarted", "finished")}
    log = Path(second[1]["log"]).read_text()
    # The log names the run inside the working directory relative to it (no folder of this machine).
    assert "resumed:" in log and f"--resume {run_folder(folder, 'sac', ENV, 1).relative_to(tmp_path)} " in log
    assert (folder / "sac" / f"{ENV}_3.abandoned-1" / "config.yml").exists()  # seed 2's first try, kept
    timing = yaml.safe_load((run_folder(folder, "sac", ENV, 1) / "sweep_timing.yml").read_text())
    assert [s["action"] for s in timing["sessions"]] == ["started", "resumed"]
    assert timing["wall_seconds"] == pytest.approx(sum(s["wall_seconds"] for s in timing["sessions"]), abs=0.11)

    third = sweep_once([0, 1, 2])
    assert {r["action"] for r in third.values()} == {"skipped"}
    # A larger step target makes finished runs partial again: they continue.
    assert run_state(run_folder(folder, "sac", ENV, 0), ENV, 2000, 20) == "partial"
    assert run_state(run_folder(folder, "sac", ENV, 0), ENV, None, 0) == "finished"


def test_a_folder_made_with_other_settings_is_refused(tiny_conf, tmp_path, fake_train):
    folder = tmp_path / "s"
    runs, _ = plan_sweep(["sac"], [0], folder, ["-conf", str(tiny_conf)], command=fake_train, cwd=tmp_path)
    run_sweep(runs, [], progress=False)
    with pytest.raises(SweepError, match=r"env_kwargs differ"):
        plan_sweep(["sac"], [0], folder, ["-conf", str(tiny_conf), "--env-kwargs", "start_layers:3"],
                   command=fake_train, cwd=tmp_path)
    other = tmp_path / "other.yml"
    entry = yaml.safe_load(tiny_conf.read_text())
    entry[ENV]["gamma"] = 0.5
    other.write_text(yaml.safe_dump(entry))
    with pytest.raises(SweepError, match=r"hyperparams differ"):
        plan_sweep(["sac"], [0], folder, ["-conf", str(other)], command=fake_train, cwd=tmp_path)
    plan_sweep(["sac"], [0, 1], folder, ["-conf", str(tiny_conf), "-n", "5000"], command=fake_train, cwd=tmp_path)


def test_sweep_over_a_local_ray_runtime(tmp_path, fake_train, capsys, monkeypatch):
    folder = tmp_path / "s"
    _behave(fake_train)
    conf = _conf_with_demos(tmp_path / "d.yml", {"path": "demos/top", "episodes": 2,
                                                 "env_kwargs": {"start_layers": 17, "blocks_per_episode": 1}})
    runs, jobs = plan_sweep(["sac", "td3"], [0, 1], folder, ["-conf", str(conf), "--eval-freq", "50",
                                                             "--final-eval-episodes", "10"], command=fake_train,
                            cwd=tmp_path)
    recordings = []
    record = sweep.record_demos_job

    def record_and_keep(job, **kwargs):
        recordings.append(record(job, **kwargs))
        return recordings[-1]

    monkeypatch.setattr(sweep, "record_demos_job", record_and_keep)
    results = run_sweep(runs, jobs, "local:2", progress=False)
    assert [(r["algo"], r["seed"], r["state"]) for r in results] == [
        ("sac", 0, "finished"), ("sac", 1, "finished"), ("td3", 0, "finished"), ("td3", 1, "finished")]
    assert "td3 seed 1: started" in capsys.readouterr().err
    # The shared recording ran once, before the runs, its attempts on Ray too.
    (done,) = recordings
    assert done["action"] == "recorded" and done["command"][-2:] == ["--ray-address", "local:2"]
    from agents.dataset import load_demos

    assert [int(ep.infos["start_layers"][0]) for ep in load_demos(str(tmp_path / "demos" / "top"))] == [17, 17]


# s: the longest a cancelled run may take to stop. Long, so that a loaded machine passes too: Ray delivers a
# cancellation in seconds on a quiet machine (this test takes ~17 s there) but took 121 s with the workers
# starved of CPU. The stand-in's long run sleeps longer still, so only the SIGTERM can have stopped it.
_GRACE = 600


def test_ctrl_c_stops_running_runs_cleanly(tiny_conf, tmp_path, fake_train):
    # The driver runs in a fresh interpreter with SIGINT ignored, as a shell's background job has it: Ray cancels a
    # running task with SIGINT, and workers that inherited it ignored never stopped (the grace ran out).
    _behave(fake_train, wait_for_sigterm=[1])
    folder = tmp_path / "s"
    driver = tmp_path / "ctrl_c_driver.py"
    driver.write_text(f"""import json, time
from agents.distributed import ray_map
from agents.sweep import plan_sweep, train_one

runs, _ = plan_sweep(["sac"], [0, 1], {str(folder)!r}, ["-conf", {str(tiny_conf)!r}], command={fake_train!r},
                     cwd={str(tmp_path)!r})
long_run = runs[1].folder
raised_at = []


def interrupt(index, result):  # Ctrl-C in the driver once the quick run is done and the long one runs
    deadline = time.monotonic() + {_GRACE}  # however long the long run takes to start on a loaded machine
    while not (long_run / "running").exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    raised_at.append(time.monotonic())
    raise KeyboardInterrupt


try:
    ray_map(train_one, runs, "local:2", on_result=interrupt, progress=False, cancel_grace={_GRACE})
except KeyboardInterrupt:
    print(json.dumps({{"stopped_after": time.monotonic() - raised_at[0], "started": (long_run / "running").exists()}}))
""")
    proc = subprocess.run([sys.executable, str(driver)], cwd=tmp_path, capture_output=True, text=True,
                          timeout=3 * _GRACE, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    assert proc.returncode == 0, proc.stderr[-2000:]
    outcome = json.loads(proc.stdout.strip().splitlines()[-1])
    assert outcome["started"], "the long run never started"
    # Stopped by the SIGTERM, not by the end of the grace (the stand-in sleeps past it): no wall-time bound, which a
    # loaded machine misses (a 20 s one failed at 31.5 s beside training).
    assert outcome["stopped_after"] < _GRACE
    long_run = run_folder(folder, "sac", ENV, 1)
    assert (long_run / "stopped_by_sigterm").read_text() == "saved"
    session = yaml.safe_load((long_run / "sweep_timing.yml").read_text())["sessions"][-1]
    assert session["returncode"] == 0 and session["action"] == "started"
    assert run_state(long_run, ENV) == "unstarted"  # the stand-in saves no model: the next sweep restarts it


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_to_the_sweeps_pid_stops_its_runs(sig, tiny_conf, tmp_path, fake_train):
    _behave(fake_train, wait_for_sigterm=[0])
    driver = tmp_path / "sweep_with_stand_in.py"
    driver.write_text("import sys\nfrom agents import sweep\n"
                      f"sweep.default_train_command = lambda: {fake_train!r}\nsys.exit(sweep.main(sys.argv[1:]))\n")
    folder = tmp_path / "s"
    # Started with SIGINT ignored, as a shell starts a background job (`jenga-sweep ... &`): the sweep takes it all
    # the same, and a signal to its own PID (not to a terminal's process group) reaches it.
    proc = subprocess.Popen([sys.executable, str(driver), "--algo", "sac", "--seeds", "0", "-f", str(folder),
                             "--no-progress", "-conf", str(tiny_conf)], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    run = run_folder(folder, "sac", ENV, 0)
    try:
        deadline = time.monotonic() + _GRACE
        while not (run / "running").exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        assert (run / "running").exists(), proc.stderr.read() if proc.poll() is not None else "no run started"
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=_GRACE)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130 and "interrupted: the runs were stopped" in err
    assert (run / "stopped_by_sigterm").read_text() == "saved"
    assert yaml.safe_load((run / "sweep_timing.yml").read_text())["sessions"][-1]["returncode"] == 0


# -- demonstrations --------------------------------------------------------------------------------
def _conf_with_demos(path: Path, demos: dict | list) -> Path:
    path.write_text(yaml.safe_dump({ENV: {"n_timesteps": 100, "env_kwargs": {"steps_per_block": 40},
                                          "demos": demos}}))
    return path


def test_demonstrations_are_recorded_once_for_every_run(tmp_path, fake_train):
    conf = _conf_with_demos(tmp_path / "d.yml", {"path": "out/demos/shared", "episodes": 2, "noise": 0.3,
                                                 "seed": 7, "env_kwargs": {"blocks_per_episode": 2}})
    runs, jobs = plan_sweep(["sac", "td3"], [0, 1, 2], tmp_path / "s", ["-conf", str(conf)], command=fake_train,
                            cwd=tmp_path)
    assert len(runs) == 6 and len(jobs) == 1
    job = jobs[0]
    assert job.used_by == ("sac", "td3") and job.path == "out/demos/shared"
    assert job.env_kwargs == {"steps_per_block": 40, "blocks_per_episode": 2}
    from agents.demos import build_parser as demos_parser

    recorded = demos_parser().parse_args(job.command()[3:])  # what python -m agents.demos receives
    assert (recorded.episodes, recorded.all, recorded.noise, recorded.seed, recorded.output) == (
        2, True, 0.3, 7, "out/demos/shared")
    assert recorded.env_kwargs == job.env_kwargs and recorded.suction_flip == 0.0 and recorded.ray_address is None
    assert demos_parser().parse_args(job.command("local:2")[3:]).ray_address == "local:2"  # --ray-address passed on
    (tmp_path / "out" / "demos" / "shared").mkdir(parents=True)  # once it exists, nothing is recorded
    assert plan_sweep(["sac"], [0], tmp_path / "s", ["-conf", str(conf)], command=fake_train, cwd=tmp_path)[1] == []


def test_every_missing_dataset_of_a_list_is_recorded(tmp_path, fake_train):
    (tmp_path / "out" / "have").mkdir(parents=True)
    conf = _conf_with_demos(tmp_path / "d.yml", [{"path": "out/have", "episodes": 2},
                                                 {"path": "out/top", "episodes": 3, "env_kwargs": {"start_layers": 17}},
                                                 "out/have"])
    runs, jobs = plan_sweep(["sac"], [0, 1], tmp_path / "s", ["-conf", str(conf)], command=fake_train, cwd=tmp_path)
    assert len(runs) == 2
    assert [(j.path, j.episodes, j.env_kwargs["start_layers"]) for j in jobs] == [("out/top", 3, 17)]


def test_a_dagger_entry_records_with_its_learner(tmp_path, fake_train):
    conf = _conf_with_demos(tmp_path / "d.yml", {"path": "out/dagger", "episodes": 4, "learner": "models/m.zip",
                                                 "seed": 9})
    (job,) = plan_sweep(["sac"], [0], tmp_path / "s", ["-conf", str(conf)], command=fake_train, cwd=tmp_path)[1]
    from agents.demos import build_parser as demos_parser

    recorded = demos_parser().parse_args(job.command()[3:])
    assert (recorded.learner, recorded.seed, recorded.noise, recorded.all) == ("models/m.zip", 9, 0.0, True)


def test_the_shipped_configurations_record_their_datasets_once(tmp_path):
    runs, jobs = plan_sweep(["sac", "td3"], [0, 1], tmp_path / "s", [], command=["true"], cwd=tmp_path)
    assert len(runs) == 4
    assert [(j.path, j.used_by, j.episodes) for j in jobs] == [
        ("out/demos/dart_cartesian_chain6", ("sac", "td3"), 240),
        ("out/demos/dart_cartesian_top9", ("sac", "td3"), 100)]
    online = str(sweep.REPO / "hyperparams" / "sac_online.yml")
    _, jobs = plan_sweep(["sac", "td3"], [0], tmp_path / "t", ["-conf", online], command=["true"], cwd=tmp_path)
    assert [(j.path, j.used_by) for j in jobs] == [("out/demos/dart_cartesian_3blocks", ("sac", "td3"))]


def test_two_recordings_into_one_path_are_refused(tmp_path):
    jobs: dict = {}
    sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2}, {}, str(tmp_path), "sac")
    sweep._add_demo_job(jobs, {"path": "./out/d", "episodes": 2}, {}, str(tmp_path), "td3")  # the same
    assert [j.used_by for j in jobs.values()] == [("sac", "td3")]
    with pytest.raises(SweepError, match="sac, td3 and ppo would record different demonstrations"):
        sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 3}, {}, str(tmp_path), "ppo")


def test_entries_that_spell_the_same_recording_differently_share_it(tmp_path):
    jobs: dict = {}
    train_env = {"blocks_per_episode": 1, "start_pose": "released"}
    sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2, "env_kwargs": {"blocks_per_episode": 6}},
                        {"blocks_per_episode": 1}, str(tmp_path), "sac")
    # the same environment with its default start pose written out: one recording
    sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2,
                               "env_kwargs": {"blocks_per_episode": 6, "start_pose": "home"}},
                        train_env, str(tmp_path), "td3")
    assert [j.used_by for j in jobs.values()] == [("sac", "td3")]
    with pytest.raises(SweepError, match="would record different demonstrations"):  # the start pose inherited
        sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2, "env_kwargs": {"blocks_per_episode": 6}},
                            train_env, str(tmp_path), "ppo")


def test_recording_job_writes_a_dataset_train_py_can_load(tmp_path):
    from agents.dataset import load_demos

    job = sweep.DemoJob(path="demos/one", episodes=1, env_kwargs={"blocks_per_episode": 1, "start_layers": 0},
                        settings={"noise": 0.2, "seed": 5}, cwd=str(tmp_path), used_by=("sac",))
    done = sweep.record_demos_job(job)
    assert done["action"] == "recorded"
    episodes = load_demos(str(tmp_path / "demos" / "one"))
    assert len(episodes) == 1
    assert sweep.record_demos_job(job)["action"] == "present"


def test_recording_job_records_with_the_yamls_expert_as_train_py_does(tmp_path):
    from agents.dataset import load_demos
    from agents.scripted import ExpertSettings
    from agents.training import load_or_record_demos

    env_kwargs, expert = {"blocks_per_episode": 1, "start_layers": 0}, {"grasp": "continuous", "descent": "graded",
                                                                      "place_yaw": 0.1047}
    job = sweep.DemoJob(path="demos/sweep", episodes=1, env_kwargs=env_kwargs, settings={"noise": 0.3, "seed": 7},
                        cwd=str(tmp_path), used_by=("sac",), expert=expert)
    sweep.record_demos_job(job)
    ours = load_demos(str(tmp_path / "demos" / "sweep"))[0]
    theirs = load_or_record_demos({"path": str(tmp_path / "demos" / "train"), "episodes": 1, "noise": 0.3, "seed": 7},
                                  env_kwargs, progress=False, expert_settings=ExpertSettings.from_yaml(expert))[0]
    np.testing.assert_array_equal(ours.actions, theirs.actions)  # the labels: the graded expert's, not the default's
    default = load_or_record_demos({"path": str(tmp_path / "demos" / "default"), "episodes": 1, "noise": 0.3,
                                    "seed": 7}, env_kwargs, progress=False)[0]
    assert ours.actions.shape != default.actions.shape or not np.array_equal(ours.actions, default.actions)


def test_two_experts_into_one_path_are_refused(tmp_path):
    jobs: dict = {}
    # the default grasp written out, then left out: one recording
    sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2}, {}, str(tmp_path), "sac", {"grasp": "balanced"})
    sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2}, {}, str(tmp_path), "td3")
    assert [j.used_by for j in jobs.values()] == [("sac", "td3")]
    with pytest.raises(SweepError, match="would record different demonstrations"):
        sweep._add_demo_job(jobs, {"path": "out/d", "episodes": 2}, {}, str(tmp_path), "ppo", {"grasp": "continuous"})


# -- the summary -----------------------------------------------------------------------------------
def _write_run(root: Path, algo: str, seed: int, steps: list[int], rates: list[float], closing: float | None,
               wall: float | None = 60.0, episodes: int = 20, tower: float | None = None) -> Path:
    """A run folder as train.py leaves it, with these numbers."""
    folder = run_folder(root, algo, ENV, seed)
    folder.mkdir(parents=True)
    (folder / "config.yml").write_text(yaml.safe_dump({"algo": algo, "env": ENV, "seed": seed,
                                                       "n_timesteps": steps[-1]}))
    (folder / f"{ENV}.zip").write_bytes(b"m")
    (folder / "progress.yml").write_text(yaml.safe_dump({"num_timesteps": steps[-1]}))
    successes = np.array([[1.0] * round(episodes * r) + [0.0] * (episodes - round(episodes * r)) for r in rates])
    np.savez(open(folder / "evaluations.npz", "wb"), timesteps=np.array(steps), successes=successes)
    if wall is not None:
        (folder / "timing.yml").write_text(yaml.safe_dump({"num_timesteps": steps[-1],
                                                           "wall_seconds_this_session": wall}))
    if closing is not None:
        (folder / "comparison").mkdir()
        row = {"episodes": 100, "block_success": closing, "block_success_ci95": [closing - 0.05, closing + 0.02],
               "tower_episodes": 10 if tower is not None else 0, "tower_success": tower,
               "tower_success_ci95": [0.0, 1.0] if tower is not None else None}
        (folder / "comparison" / "results.json").write_text(json.dumps(
            {"summary": {str(folder / f"{ENV}.zip"): row, "scripted": {"block_success": 1.0}}}))
    return folder


def test_summary_across_seeds(tmp_path):
    closing = {0: 0.2, 1: 0.8, 2: 0.9, 3: 1.0}
    for seed, value in closing.items():
        _write_run(tmp_path, "sac", seed, [0, 500, 1000], [0.0, 0.5, value], value, wall=60.0 * (seed + 1),
                   tower=value / 2)
    _write_run(tmp_path, "td3", 0, [0, 500, 1000], [0.0, 0.25, 0.5], None, wall=None)
    # Whole builds in the periodic evaluation (chain_eval) of two SAC seeds: the last, and the first beside it.
    for seed, complete in ((0, 1), (1, 3)):
        builds = [1.0] * complete + [0.0] * (4 - complete)
        blocks = [1.0] * (54 * complete + 50) + [0.0] * (54 * (4 - complete) - 50)
        write_evaluations(run_folder(tmp_path, "sac", ENV, seed), [0, 1000], [[0.0] * 4, builds], "tower",
                          [[0.0] * 216, blocks])
    summary = summarize_sweep(tmp_path, reps=REPS, seed=1)
    sac = summary["aggregates"]["SAC"]
    block = sac["closing_block_success"]
    values = np.array(list(closing.values()))
    assert block["n"] == 4
    assert block["mean"] == pytest.approx(values.mean())  # 0.725
    assert block["iqm"] == pytest.approx(np.sort(values)[1:3].mean())  # the middle two: 0.85
    for name in ("mean", "iqm"):
        lo, hi = block[f"{name}_ci95"]
        assert values.min() <= lo <= block[name] <= hi <= values.max()
        assert hi - lo > 0.05  # four seeds this far apart leave a wide interval
    assert sac["closing_tower_success"]["mean"] == pytest.approx(values.mean() / 2)
    assert sac["last_eval_success"]["mean"] == pytest.approx(values.mean())
    assert sac["wall_seconds"] == {"n": 4, "mean": 150.0, "min": 60.0, "max": 240.0}
    assert sac["last_tower_success"]["n"] == 2 and sac["last_tower_success"]["mean"] == pytest.approx(0.5)
    assert sac["last_tower_blocks"]["mean"] == pytest.approx((104 + 212) / 2 / 216)
    assert sac["first_tower_success"]["n"] == 2 and sac["first_tower_success"]["mean"] == 0.0  # the start's builds
    td3 = summary["aggregates"]["TD3"]
    assert "closing_block_success" not in td3 and td3["last_eval_success"]["mean"] == pytest.approx(0.5)
    band = summary["curves"]["SAC"]
    assert band["timesteps"] == [0, 500, 1000] and band["seeds"] == 4
    assert band["mean"] == pytest.approx([0.0, 0.5, values.mean()])
    assert band["ci95_low"][:2] == pytest.approx([0.0, 0.5]) and band["ci95_high"][:2] == pytest.approx([0.0, 0.5])
    assert band["ci95_low"][2] < values.mean() < band["ci95_high"][2]
    # The same numbers in the three files.
    assert json.loads((tmp_path / "sweep_summary.json").read_text())["aggregates"] == summary["aggregates"]
    markdown = (tmp_path / "sweep_summary.md").read_text()
    assert "| SAC | 0 | `sac/JengaTower-v0_1` | 1000/1000 | 20.0% [15.0%, 22.0%] of 100 | 10.0%" in markdown
    assert f"| SAC | closing comparison, per-block success | 4 | {block['iqm']:.1%} [" in markdown
    assert "| TD3 | 0 |" in markdown and "| - | 50.0% at 1000 | - | - |" in markdown
    assert "| 3/4 complete 75.0% [" in markdown and "98.1% of blocks | 0/4 complete 0.0% [" in markdown
    assert "0.0% of blocks at 0 |" in markdown  # the first evaluation's builds, at step 0
    png = (tmp_path / "sweep_summary.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    # The bootstrap is seeded: the same call gives the same intervals.
    assert summarize_sweep(tmp_path, reps=REPS, seed=1)["aggregates"] == summary["aggregates"]


def test_summary_of_clone_only_runs(tmp_path):
    # One evaluation each (n_timesteps 0), with whole builds: no curve, the two scores per seed.
    for seed, complete in ((0, 19), (1, 15), (2, 20)):
        folder = _write_run(tmp_path, "sac", seed, [0], [1.0], None)
        write_evaluations(folder, [0], [[1.0] * complete + [0.0] * (20 - complete)], "tower",
                          [[1.0] * (54 * complete) + [0.0] * (54 * (20 - complete))])
    summary = summarize_sweep(tmp_path, reps=REPS, seed=0)
    towers = summary["aggregates"]["SAC"]["last_tower_success"]
    assert towers["n"] == 3 and towers["mean"] == pytest.approx(0.9) and towers["iqm"] == pytest.approx(0.9)
    lo, hi = towers["mean_ci95"]
    assert 0.75 <= lo < 0.9 < hi <= 1.0
    assert (tmp_path / "sweep_summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| SAC | last periodic evaluation, whole tower | 3 | 90.0% [" in (tmp_path / "sweep_summary.md").read_text()


def test_summary_of_runs_evaluated_once_after_different_steps(tmp_path):
    # DAgger rounds with --eval-freq 0 (hyperparams/sac_pixels.yml): one evaluation per run, at its own learner
    # steps. No band over seeds (they share no steps); each run's evaluation and the interval across seeds stay.
    for seed, (steps, rate) in enumerate(((58_951, 0.8), (58_673, 0.9), (59_590, 0.85))):
        config = _write_run(tmp_path, "sac", seed, [steps], [rate], None) / "config.yml"
        config.write_text(yaml.safe_dump({**yaml.safe_load(config.read_text()), "n_timesteps": 0}))
    summary = summarize_sweep(tmp_path, reps=REPS, seed=0)
    assert summary["curves"] == {}
    last = summary["aggregates"]["SAC"]["last_eval_success"]
    assert last["n"] == 3 and last["mean"] == pytest.approx(0.85)
    assert "| `sac/JengaTower-v0_2` | 58673 | - | - | 90.0% at 58673 |" in (tmp_path / "sweep_summary.md").read_text()
    assert (tmp_path / "sweep_summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_summary_of_runs_whose_periodic_evaluation_is_chained_only(tmp_path):
    # eval_episodes: 0 and a chain_eval (hyperparams/ppo_residual.yml): the chained episodes are the curve.
    for seed, last in ((1, 14), (2, 18)):
        folder = _write_run(tmp_path, "ppo", seed, [0, 100], [], None, episodes=0)
        complete = [[1.0] * 18, [1.0] * last + [0.0] * (18 - last)]
        blocks = [[1.0] * 54, [1.0] * (3 * last) + [0.0] * (54 - 3 * last)]
        write_evaluations(folder, [0, 100], complete, "chain", blocks)
    summary = summarize_sweep(tmp_path, reps=REPS, seed=0)
    last = summary["aggregates"]["PPO"]["last_eval_success"]
    assert last["n"] == 2 and last["mean"] == pytest.approx((14 + 18) / 36)
    assert summary["curves"]["PPO"]["mean"] == pytest.approx([1.0, (14 + 18) / 36])
    markdown = (tmp_path / "sweep_summary.md").read_text()
    assert "nan" not in markdown and "| 77.8% at 100 (chained episodes complete) |" in markdown


def test_curve_band_on_different_evaluation_steps():
    a = ([0, 100, 200, 300], [0.0, 0.2, 0.4, 0.6])
    b = ([0, 150, 300], [0.0, 0.6, 0.6])
    band = seed_curve_band([a, b], reps=REPS)
    assert band["timesteps"] == [0, 300]  # the steps both have
    assert band["mean"] == pytest.approx([0.0, 0.6])
    c = ([50, 250], [0.5, 0.5])
    band = seed_curve_band([a, c], reps=REPS)  # no common step: interpolated within [50, 250]
    assert band["timesteps"] == [50, 100, 200, 250]
    assert band["mean"] == pytest.approx([(0.1 + 0.5) / 2, (0.2 + 0.5) / 2, (0.4 + 0.5) / 2, (0.5 + 0.5) / 2])
    with pytest.raises(ValueError, match="no common range"):
        seed_curve_band([([0, 10], [0, 1]), ([20, 30], [0, 1])], reps=REPS)


def test_collect_runs_ignores_abandoned_folders_and_reports_wall_source(tmp_path):
    run = _write_run(tmp_path, "sac", 0, [0, 10], [0.0, 1.0], 1.0, wall=12.0)
    aside = run.with_name(run.name + ".abandoned-1")
    aside.mkdir()
    (aside / "config.yml").write_text(yaml.safe_dump({"algo": "sac", "seed": 0}))
    (run / "sweep_timing.yml").write_text(yaml.safe_dump({"wall_seconds": 30.5, "sessions": []}))
    records = collect_runs(tmp_path)
    assert [(r["run"], r["wall_seconds"], r["wall_source"]) for r in records] == [
        (f"sac/{ENV}_1", 30.5, "sweep sessions")]
    assert records[0]["closing"]["expert_block_success"] == 1.0


def test_summarize_only_command(tmp_path, capsys):
    for seed in (0, 1):
        _write_run(tmp_path, "td3", seed, [0, 100], [0.0, 0.5 + 0.25 * seed], 0.5 + 0.25 * seed)
    assert main(["--summarize-only", "-f", str(tmp_path), "--reps", str(REPS)]) == 0
    out = capsys.readouterr().out
    assert "| TD3 | 1 | `td3/JengaTower-v0_2` |" in out
    assert (tmp_path / "sweep_summary.png").exists()
    with pytest.raises(SystemExit) as exit_info:
        main(["--summarize-only", "-f", str(tmp_path / "empty")])
    assert exit_info.value.code == 2
    assert "no run folders" in capsys.readouterr().err


# -- end to end, with the real train.py --------------------------------------------------------------
def test_tiny_sweep_end_to_end(tmp_path, monkeypatch):
    conf = tmp_path / "tiny_sac.yml"
    conf.write_text(yaml.safe_dump({ENV: {
        "n_timesteps": 120, "policy": "MultiInputPolicy", "buffer_size": 2000, "learning_starts": 50,
        "batch_size": 32, "env_kwargs": {"steps_per_block": 40, "blocks_per_episode": 1, "start_layers": 0},
        "policy_kwargs": {"net_arch": [32, 32]}}}))
    monkeypatch.chdir(tmp_path)
    assert main(["--algo", "sac", "--seeds", "0", "1", "-f", "sweep", "-conf", str(conf), "--eval-freq", "60",
                 "--eval-episodes", "1", "--final-eval-episodes", "1", "--save-freq", "0", "--reps", str(REPS)]) == 0
    summary = json.loads((tmp_path / "sweep" / "sweep_summary.json").read_text())
    assert [(r["seed"], r["steps"]) for r in summary["runs"]] == [(0, 120), (1, 120)]
    assert summary["aggregates"]["SAC"]["closing_block_success"]["n"] == 2
    assert summary["curves"]["SAC"]["timesteps"][-1] == 120
