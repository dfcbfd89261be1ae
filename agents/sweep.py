"""Training runs over seeds (and algorithms), fanned out as Ray tasks, and their summary across seeds.

``python -m agents.sweep --algo sac --algo td3 --seeds 0 1 2 -f logs/sweep [train.py flags] [--ray-address local]``
runs ``train.py`` once per (algorithm, seed), each in its own subprocess, as a Ray task
(:func:`agents.distributed.ray_map`) holding as many CPUs as the run has environments; without
``--ray-address`` the runs go one after another on this machine. Any other flag is ``train.py``'s and is
passed to every run (``-conf``, ``-n``, ``--env-kwargs``, ``--eval-freq``, ``--final-eval-episodes``, ...);
the sweep sets ``--algo``, ``--env``, ``--seed``, ``-f`` and the run folder itself.

**Layout** (rl-baselines3-zoo's, as ``train.py``): seed S of algorithm A is the run
``DIR/A/<env>_<S+1>/`` (run ids start at 1, as the zoo's), chosen with ``train.py --run-id``; its
``train.py`` output goes to ``DIR/sweep_logs/A_<env>_<S+1>.log`` and the wall time of every session the
sweep ran to ``sweep_timing.yml`` in the run folder.

**Rerunning** the same command continues the sweep: a finished run (its model saved at the target step
count, and the closing comparison written unless ``--final-eval-episodes 0``) is skipped, an interrupted
one is continued with ``train.py --resume``, and one that stopped before its first checkpoint (no model
to continue) is moved aside to ``<run>.abandoned-<n>`` and started again. A run folder made with other
settings (hyperparameters, environment arguments, demonstrations) is an error before anything starts:
give another ``-f``. Ctrl-C stops every run cleanly (``train.py`` saves on SIGTERM).

**Demonstrations** a configuration records on first use (the YAML's ``demos:`` entry) are recorded once,
before the runs start, with the same settings ``train.py`` would use (``python -m agents.demos``), and shared
by every seed and algorithm that names the same dataset. With ``--ray-address`` the recording gets it too:
its attempts are Ray tasks (:mod:`agents.recording`), before the runs take the CPUs.

**Summary** (:mod:`agents.sweep_summary`, also alone: ``python -m agents.sweep --summarize-only -f DIR``):
``DIR/sweep_summary.{json,md,png}``, per seed and across seeds with bootstrap intervals.

A cluster (:mod:`agents.distributed`) must see ``DIR``, the demonstrations and the working directory at
the same paths on every machine (a shared filesystem).
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from datetime import datetime, timezone
from functools import partial
from pathlib import Path
from typing import Any

import yaml

from agents.cli import signals_interrupt
from agents.dagger import DaggerSettings, rounds_done
from agents.distributed import RayConnectionError, TaskError, add_ray_argument, ray_map, ray_runtime
from agents.policies import ALGOS
from agents.recording import demo_settings
from agents.runs import (
    COMPARISON,
    CONFIG,
    SWEEP_TIMING,
    model_file,
    portable_command,
    read_yaml,
    steps_done,
    write_yaml,
)
from agents.runs import run_folder as _run_folder
from agents.scripted import ExpertSettings
from agents.stats import DEFAULT_REPS
from agents.supervise import exclusive_lock, run_supervised
from agents.sweep_summary import SUMMARY, collect_runs, summarize_sweep
from agents.training import TrainConfig, demo_entries, recording_env_kwargs
from agents.training import build_parser as build_train_parser
from jenga_gym import ENV_ID
from jenga_gym.extras import exits_on_missing_extra, require

__all__ = ["RunSpec", "DemoJob", "run_id", "run_folder", "run_state", "plan_sweep", "train_one", "record_demos_job",
           "collect_runs", "summarize_sweep", "build_parser", "main"]

REPO = Path(__file__).resolve().parent.parent
LOGS = "sweep_logs"
RUN_ID_FLAG = "--run-id"
# train.py's flags the sweep sets for every run (destination: flag); among the pass-through flags they would
# contradict it.
_OWN_TRAIN_FLAGS = {"seed": "--seed", "algo": "--algo", "env": "--env", "log_folder": "-f/--log-folder",
                    "resume": "--resume", "run_id": RUN_ID_FLAG, "no_progress": "--no-progress"}
# What makes two runs the same experiment; the step target may grow (a rerun with a larger -n continues).
_IDENTITY_KEYS = ("algo", "env", "seed", "env_kwargs", "hyperparams", "demos")


class SweepError(ValueError):
    """The sweep cannot start as asked (the message says why)."""


# -- runs and their state --------------------------------------------------------------------------
def run_id(seed: int) -> int:
    """The run id (``<env>_<id>``) of a seed: seed + 1, run ids starting at 1 as rl-baselines3-zoo's."""
    return int(seed) + 1


def run_folder(log_folder: str | Path, algo: str, env_id: str, seed: int) -> Path:
    """``<log_folder>/<algo>/<env_id>_<seed + 1>``."""
    return _run_folder(log_folder, algo, env_id, run_id(seed))


def run_state(folder: Path, env_id: str, target_steps: int | None = None, final_eval_episodes: int = 100) -> str:
    """Where a run folder stands.

    :param target_steps: the steps the run should reach (None: its ``config.yml``'s ``n_timesteps``)
    :param final_eval_episodes: the closing comparison's episodes (0: none is expected)
    :return: ``"missing"`` (no ``config.yml``), ``"unstarted"`` (a config but no model to continue),
        ``"partial"`` (a model short of the target, or no closing comparison yet) or ``"finished"``
    """
    config = read_yaml(folder / CONFIG)
    if not config:
        return "missing"
    if not model_file(folder, env_id).is_file():
        return "unstarted"
    target = int(target_steps if target_steps is not None else config.get("n_timesteps", 0))
    if steps_done(folder) < target:
        return "partial"
    if len(rounds_done(folder)) < DaggerSettings.from_yaml((config.get("hyperparams") or {}).get("dagger")).rounds:
        return "partial"  # its DAgger rounds are not all done
    if final_eval_episodes > 0 and not (folder / COMPARISON / "results.json").is_file():
        return "partial"
    return "finished"


def default_train_command() -> list[str]:
    """``train.py`` of this checkout, else ``agents.training.main`` of the installed package."""
    script = REPO / "train.py"
    if script.is_file():
        return [sys.executable, str(script)]
    return [sys.executable, "-c", "import sys; from agents.training import main; sys.argv[0] = 'train.py'; main()"]


@dataclass(frozen=True)
class RunSpec:
    """One training run of the sweep, everything its Ray task needs.

    :param algo: the algorithm
    :param env_id: the Gymnasium id
    :param seed: the training seed
    :param log_folder: the sweep's ``-f``, absolute
    :param train_args: the pass-through ``train.py`` flags
    :param target_steps: ``-n`` if given (None: the run's own ``n_timesteps``)
    :param final_eval_episodes: ``--final-eval-episodes`` (the closing comparison expected)
    :param num_cpus: CPUs the run holds (its ``n_envs``)
    :param command: how to start ``train.py``
    :param cwd: working directory of ``train.py`` (relative paths in the flags and the YAML are from there)
    """

    algo: str
    env_id: str
    seed: int
    log_folder: str
    train_args: tuple[str, ...]
    target_steps: int | None
    final_eval_episodes: int
    num_cpus: int
    command: tuple[str, ...]
    cwd: str

    @property
    def folder(self) -> Path:
        return run_folder(self.log_folder, self.algo, self.env_id, self.seed)

    @property
    def log(self) -> Path:
        return Path(self.log_folder) / LOGS / f"{self.algo}_{self.folder.name}.log"

    def state(self) -> str:
        return run_state(self.folder, self.env_id, self.target_steps, self.final_eval_episodes)

    def new_run_command(self) -> list[str]:
        return [*self.command, "--algo", self.algo, "--env", self.env_id, "--seed", str(self.seed),
                "-f", self.log_folder, RUN_ID_FLAG, str(run_id(self.seed)), "--no-progress", *self.train_args]

    def resume_command(self) -> list[str]:
        # train.py takes what the run is from its config.yml; the session flags (-n, --eval-freq, ...) still apply.
        return [*self.command, "--resume", str(self.folder), "--no-progress", *self.train_args]


def _move_aside(folder: Path) -> Path:
    """Rename a run folder that cannot be continued to ``<name>.abandoned-<n>`` (kept for its logs)."""
    n = 1
    while folder.with_name(f"{folder.name}.abandoned-{n}").exists():
        n += 1
    target = folder.with_name(f"{folder.name}.abandoned-{n}")
    folder.rename(target)
    return target


def _record_session(folder: Path, session: dict) -> float:
    """Append a session to the run's ``sweep_timing.yml``. :return: the total wall seconds so far"""
    path = folder / SWEEP_TIMING
    data = read_yaml(path) if path.exists() else {}
    sessions = [*data.get("sessions", []), session]
    total = round(sum(float(s["wall_seconds"]) for s in sessions), 1)
    write_yaml(path, {"wall_seconds": total, "sessions": sessions}, sort_keys=False)
    return total


def train_one(spec: RunSpec) -> dict[str, Any]:
    """Bring one run to its target: skip it if finished, resume it if interrupted, else start it (the Ray task
    of a sweep; a retry after a worker died lands here again and resumes).

    :return: ``algo``, ``seed``, ``run``, ``action`` (``skipped``, ``resumed``, ``started``, ``restarted``),
        ``returncode``, ``state`` after the session, ``wall_seconds`` of it and ``log``
    """
    with exclusive_lock(spec.folder.with_name(f".{spec.folder.name}.lock")) as lock:
        state = spec.state()
        result = {"algo": spec.algo, "seed": spec.seed, "run": str(spec.folder), "log": str(spec.log),
                  "returncode": 0, "wall_seconds": 0.0}
        if state == "finished":
            return {**result, "action": "skipped", "state": state}
        if state == "partial":
            action, command = "resumed", spec.resume_command()
        else:
            action = "started"
            if spec.folder.exists() and any(spec.folder.iterdir()):
                _move_aside(spec.folder)
                action = "restarted"
            command = spec.new_run_command()
        spec.log.parent.mkdir(parents=True, exist_ok=True)
        started = datetime.now(timezone.utc)
        start = time.perf_counter()
        exit_code: list[int] = []
        try:
            with open(spec.log, "a") as log:
                line = portable_command(command, spec.cwd)
                log.write(f"\n=== {started.isoformat(timespec='seconds')} {action}: {line}\n")
                log.flush()
                run_supervised(command, spec.cwd, log, pass_fds=(lock.fileno(),), on_exit=exit_code.append)
        finally:
            wall = round(time.perf_counter() - start, 1)
            returncode = exit_code[0] if exit_code else None
            if spec.folder.is_dir():
                _record_session(spec.folder, {"started": started.isoformat(timespec="seconds"), "action": action,
                                              "wall_seconds": wall, "returncode": returncode})
        return {**result, "action": action, "returncode": returncode, "wall_seconds": wall, "state": spec.state()}


# -- demonstrations --------------------------------------------------------------------------------
@dataclass(frozen=True)
class DemoJob:
    """A demonstration dataset to record before the runs (a YAML ``demos:`` entry whose path is missing).

    :param path: the dataset's path, as the YAML gives it (relative to ``cwd``)
    :param episodes: ``episodes`` of the entry
    :param env_kwargs: the training's environment arguments with the entry's ``env_kwargs`` over them
    :param settings: the entry's recording settings (:func:`agents.recording.demo_settings`), where given
    :param cwd: working directory
    :param used_by: the algorithms whose runs load it
    :param expert: the YAML's ``expert`` entry (:class:`agents.scripted.ExpertSettings` fields; empty: the
        defaults), which records it, as train.py's recording would
    """

    path: str
    episodes: int
    env_kwargs: dict[str, Any]
    settings: dict[str, Any]
    cwd: str
    used_by: tuple[str, ...]
    expert: dict[str, Any] = field(default_factory=dict)

    def command(self, ray_address: str | None = None) -> list[str]:
        """``python -m agents.demos`` recording it, its attempts as Ray tasks at ``ray_address`` if given."""
        # The same recording as train.py's: every episode kept (--all), DART settings of the entry.
        cmd = [sys.executable, "-m", "agents.demos", "--episodes", str(self.episodes), "--all", "--output", self.path,
               "--no-progress"]
        for key, value in self.settings.items():
            cmd += ["--" + key.replace("_", "-"), str(value)]
        if self.env_kwargs:
            cmd += ["--env-kwargs", *(f"{k}:{json.dumps(v)}" for k, v in self.env_kwargs.items())]
        if self.expert:
            cmd += ["--expert", *(f"{k}:{json.dumps(v)}" for k, v in self.expert.items())]
        if ray_address is not None:
            cmd += ["--ray-address", ray_address]
        return cmd


def record_demos_job(job: DemoJob, ray_address: str | None = None) -> dict[str, Any]:
    """Record one dataset with ``python -m agents.demos`` (its attempts on Ray at ``ray_address`` if given).

    :return: ``path``, ``action`` (``present``: nothing to do, or ``recorded``), ``wall_seconds``, and for a
        recording its ``command`` and the end of its ``output``
    :raise RuntimeError: the recording failed (its output in the message)
    """
    if Path(job.cwd, job.path).exists():
        return {"path": job.path, "action": "present", "wall_seconds": 0.0}
    start = time.perf_counter()
    command = job.command(ray_address)
    # Supervised, as the runs are: a stopped sweep SIGTERMs the recording, which then shuts its Ray runtime down
    # (a plain subprocess.run would SIGKILL it and leave Ray's agents behind).
    with tempfile.TemporaryFile("w+") as log:
        returncode = run_supervised(command, job.cwd, log)
        log.seek(0)
        output = log.read()
    if returncode != 0:
        raise RuntimeError(f"recording the demonstrations {job.path!r} failed (exit {returncode}): {output[-2000:]}")
    return {"path": job.path, "action": "recorded", "wall_seconds": round(time.perf_counter() - start, 1),
            "command": command, "output": output.strip()[-500:]}


# -- planning --------------------------------------------------------------------------------------
def _normalised(value):
    """``value`` as a YAML file returns it (what config.yml holds), for comparison."""
    return yaml.safe_load(yaml.safe_dump(value))


def _own_flags_given(train_args: Sequence[str], prog: str) -> list[str]:
    """The flags among ``train_args`` that the sweep sets itself, as ``train.py``'s parser reads them (an
    abbreviation such as ``--se 3`` and an attached value such as ``--seed=3`` or ``-fDIR`` included): each
    own destination defaults to a marker, and one that no longer holds it was given. A bad flag exits 2."""
    unset = object()
    probe = build_train_parser()
    probe.prog = prog
    probe.set_defaults(**{dest: unset for dest in _OWN_TRAIN_FLAGS})
    given, _ = probe.parse_known_args(list(train_args))
    return [flag for dest, flag in _OWN_TRAIN_FLAGS.items() if getattr(given, dest) is not unset]


def plan_sweep(algos: Sequence[str], seeds: Sequence[int], log_folder: str | Path, train_args: Sequence[str],
               env_id: str = ENV_ID, command: Sequence[str] | None = None,
               cwd: str | Path | None = None) -> tuple[list[RunSpec], list[DemoJob]]:
    """The runs and demonstration recordings of a sweep, every check done before any work.

    :param algos: algorithms, distinct, each of :data:`agents.policies.ALGOS`
    :param seeds: training seeds, distinct, >= 0
    :param log_folder: ``-f`` of every run
    :param train_args: ``train.py`` flags for every run (not those the sweep sets itself)
    :param command: how to start ``train.py`` (default :func:`default_train_command`)
    :param cwd: working directory of the runs (default this process's)
    :raise SweepError: anything that would make a run fail or contradict an earlier one
    """
    algos, seeds, train_args = list(algos), [int(s) for s in seeds], list(train_args)
    if not algos:
        raise SweepError("give at least one --algo")
    unknown = [a for a in algos if a not in ALGOS]
    if unknown:
        raise SweepError(f"unknown --algo {unknown[0]!r}: choose from {list(ALGOS)}")
    if len(set(algos)) < len(algos):
        raise SweepError(f"--algo given twice: {sorted({a for a in algos if algos.count(a) > 1})}")
    if not seeds:
        raise SweepError("give at least one seed with --seeds")
    if len(set(seeds)) < len(seeds):
        raise SweepError(f"--seeds lists a seed more than once: {sorted({s for s in seeds if seeds.count(s) > 1})}")
    if min(seeds) < 0:
        raise SweepError(f"--seeds must be >= 0, got {min(seeds)}")
    parser = build_train_parser()
    parser.prog = "python -m agents.sweep (a train.py flag)"
    own = _own_flags_given(train_args, parser.prog)
    if own:
        raise SweepError(f"{own[0]} (given in full or abbreviated) is a flag the sweep sets for every run; give "
                         f"seeds with --seeds, algorithms with --algo, the folder with -f")
    cwd = str(Path(cwd or os.getcwd()).resolve())
    log_folder = str(Path(cwd, log_folder).resolve())
    runs, demos = [], {}
    for algo in algos:
        for k, seed in enumerate(seeds):
            # Each run's settings as its train.py will take them (the flags the sweep adds included): one
            # source of truth for the run's resources, its demonstrations and the check against its folder.
            args = parser.parse_args([*train_args, "--algo", algo, "--env", env_id, "--seed", str(seed),
                                      RUN_ID_FLAG, str(run_id(seed))])  # exits 2 on a bad flag
            if args.demos and not Path(cwd, args.demos).exists():
                raise SweepError(f"--demos {args.demos!r} does not exist")
            try:
                config = TrainConfig.from_args(args)
            except (FileNotFoundError, ValueError) as exc:
                raise SweepError(str(exc)) from None
            if k == 0:  # the seeds of an algorithm share their demonstrations
                for entry in demo_entries(config.demos):
                    if isinstance(entry, dict) and not Path(cwd, str(entry["path"])).exists():
                        _add_demo_job(demos, entry, config.env_kwargs, cwd, algo, config.hyperparams.get("expert"))
            spec = RunSpec(algo=algo, env_id=env_id, seed=seed, log_folder=log_folder, train_args=tuple(train_args),
                           target_steps=args.n_timesteps, final_eval_episodes=args.final_eval_episodes,
                           num_cpus=config.n_envs, command=tuple(command or ()), cwd=cwd)
            _check_same_experiment(spec, config)
            runs.append(spec)
    if command is None:
        runs = [replace(spec, command=tuple(default_train_command())) for spec in runs]
    return runs, list(demos.values())


def _add_demo_job(jobs: dict[str, DemoJob], spec: dict, env_kwargs: dict, cwd: str, algo: str,
                  expert: dict | None = None) -> None:
    """One job per dataset path; two configurations recording different data into one path is an error."""
    if "episodes" not in spec:
        raise SweepError(f"the demos entry for {spec['path']!r} ({algo}) has no 'episodes' to record")
    job = DemoJob(path=str(spec["path"]), episodes=int(spec["episodes"]),
                  env_kwargs=recording_env_kwargs(spec, env_kwargs),
                  settings=demo_settings(spec), cwd=cwd,
                  used_by=(algo,), expert=dict(expert or {}))
    key = str(Path(cwd, job.path).resolve())
    if key not in jobs:
        jobs[key] = job
        return
    other = jobs[key]
    if ((other.episodes, _without_defaults(other.env_kwargs), other.settings, ExpertSettings.from_yaml(other.expert))
            != (job.episodes, _without_defaults(job.env_kwargs), job.settings, ExpertSettings.from_yaml(job.expert))):
        raise SweepError(f"{', '.join(other.used_by)} and {algo} would record different demonstrations into "
                         f"{job.path!r}; give one of them another demos path")
    jobs[key] = DemoJob(**{**asdict(other), "used_by": (*other.used_by, algo)})


def _without_defaults(env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """``env_kwargs`` less the arguments that say what the recording environment's default is anyway, so two
    entries that spell the same environment differently (one with ``start_pose: home``, one without) agree."""
    import gymnasium as gym
    from gymnasium.envs.registration import load_env_creator

    spec = gym.spec(ENV_ID)
    creator = load_env_creator(spec.entry_point) if isinstance(spec.entry_point, str) else spec.entry_point
    defaults = {name: p.default for name, p in inspect.signature(creator).parameters.items()
                if p.default is not inspect.Parameter.empty}
    defaults.update(spec.kwargs)
    missing = object()
    return {k: v for k, v in env_kwargs.items() if defaults.get(k, missing) != v}


def _check_same_experiment(spec: RunSpec, config: TrainConfig) -> None:
    """Refuse a run folder whose ``config.yml`` is another experiment than ``config`` (the run's settings)."""
    saved = read_yaml(spec.folder / CONFIG)
    if not saved:
        return
    settings = config.run_settings()
    differing = [k for k in _IDENTITY_KEYS if _normalised(saved.get(k)) != _normalised(settings[k])]
    if differing:
        raise SweepError(f"{spec.folder} was made with other settings ({', '.join(differing)} differ from this "
                         f"command's); use another -f folder, or the command that made it")


# -- running ---------------------------------------------------------------------------------------
def run_sweep(runs: list[RunSpec], demo_jobs: list[DemoJob], address: str | None = None,
              progress: bool = True) -> list[dict[str, Any]]:
    """Record the demonstrations, then bring every run to its target (:func:`train_one`), over Ray when
    ``address`` is given.

    :return: one result of :func:`train_one` per run (a run whose task failed: ``action`` "failed")
    :raise TaskError: a recording failed (no run started)
    """
    def report(index: int, result: dict) -> None:
        verdict = "ok" if result["returncode"] == 0 else f"FAILED (exit {result['returncode']}, see {result['log']})"
        print(f"{result['algo']} seed {result['seed']}: {result['action']}, {result['wall_seconds']:.0f} s, "
              f"{result['state']} - {verdict}", file=sys.stderr, flush=True)

    if demo_jobs:
        where = "" if address is None else f", the attempts on Ray ({address})"
        print(f"recording {len(demo_jobs)} demonstration dataset(s) first{where}: "
              f"{', '.join(j.path for j in demo_jobs)}", file=sys.stderr, flush=True)
        # One after another from here: each recording spreads its own attempts over the Ray runtime (a local one
        # of its own, started before the runs' runtime, so the two never hold this machine's CPUs at once).
        ray_map(partial(record_demos_job, ray_address=address), demo_jobs, None, desc="demonstrations",
                progress=progress)

    def go() -> list[dict]:
        try:
            # cancel_grace: on Ctrl-C, time for train.py to save a model and a replay buffer of 200+ MB.
            return ray_map(train_one, runs, address, desc="runs", num_cpus=lambda spec: spec.num_cpus,
                           max_retries=2, on_result=report, progress=progress, cancel_grace=180)
        except TaskError as exc:
            for index, error in exc.errors.items():
                spec = runs[index]
                print(f"{spec.algo} seed {spec.seed}: the task failed: {error}", file=sys.stderr)
                exc.results[index] = {"algo": spec.algo, "seed": spec.seed, "run": str(spec.folder),
                                      "action": "failed", "returncode": None, "state": spec.state(),
                                      "wall_seconds": 0.0, "log": str(spec.log), "error": str(error)}
            return exc.results

    if address is None:
        return go()
    with ray_runtime(address):  # one runtime for the recordings and the runs
        return go()


# -- command line ----------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    # allow_abbrev=False: train.py's --seed must not pass for an abbreviation of --seeds.
    parser = argparse.ArgumentParser(prog="python -m agents.sweep", allow_abbrev=False,
                                     description=__doc__.splitlines()[0],
                                     epilog="Any other flag is train.py's and goes to every run.")

    parser.add_argument("--algo", action="append", default=[], choices=list(ALGOS),
                        help="an algorithm (repeat for several)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[], metavar="SEED", help="training seeds")
    parser.add_argument("-f", "--log-folder", required=True, metavar="DIR",
                        help="the sweep's folder: runs in DIR/<algo>/<env>_<n>/")
    parser.add_argument("--env", default=ENV_ID, help="environment id")
    add_ray_argument(parser, "the training runs")
    parser.add_argument("--summarize-only", action="store_true", help="only write the summary of the runs in -f")
    parser.add_argument("--reps", type=int, default=DEFAULT_REPS,
                        help=f"bootstrap resamples per interval (default {DEFAULT_REPS})")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python -m agents.sweep``: the runs, then the summary (:func:`summarize_sweep`) of ``-f``.

    :return: 0, or 1 when a run did not finish (usage errors exit 2, Ctrl-C 130)
    """

    parser = build_parser()
    args, train_args = parser.parse_known_args(argv)
    require("ray", "the sweep's interval estimates across seeds")
    if not args.summarize_only:
        require("train", "the sweep's training runs")
    if args.reps < 1:
        parser.error(f"--reps must be >= 1, got {args.reps}")
    failed = []
    if not args.summarize_only:
        if not args.algo:
            parser.error("give at least one --algo (or --summarize-only)")
        try:
            runs, demo_jobs = plan_sweep(args.algo, args.seeds, args.log_folder, train_args, env_id=args.env)
        except SweepError as exc:
            parser.error(str(exc))
        for spec in runs:
            print(f"{spec.algo} seed {spec.seed}: {spec.folder} ({spec.state()})", file=sys.stderr)
        try:
            with signals_interrupt():  # a kill by PID stops the runs as Ctrl-C does
                results = run_sweep(runs, demo_jobs, args.ray_address, progress=not args.no_progress)
        except (RayConnectionError, TaskError) as exc:
            parser.exit(2, f"error: {exc}\n")
        except KeyboardInterrupt:
            parser.exit(130, "\ninterrupted: the runs were stopped (train.py saves on SIGTERM); run the same "
                             "command again to continue them\n")
        failed = [r for r in results if r["returncode"] != 0 or r["state"] != "finished"]
    elif train_args:
        parser.error(f"--summarize-only takes no train.py flags, got {' '.join(train_args)}")
    try:
        summarize_sweep(args.log_folder, reps=args.reps)
    except FileNotFoundError as exc:
        parser.exit(2, f"error: {exc}\n")
    root = Path(args.log_folder)
    print((root / f"{SUMMARY}.md").read_text())
    print(f"wrote {root / SUMMARY}.json, .md and .png", file=sys.stderr)
    if failed:
        print(f"{len(failed)} run(s) did not finish: {', '.join(r['run'] for r in failed)} (logs in "
              f"{root / LOGS}); run the same command again to continue them", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
