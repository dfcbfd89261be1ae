"""Record demonstrations of the scripted expert as a Minari dataset, to seed a replay buffer or pretrain.

``python -m agents.demos --episodes 200 --output out/demos`` records 200 successful episodes of
:class:`agents.scripted.ScriptedExpert` and prints what it wrote; ``--noise S --suction-flip P
--all`` records DART demonstrations instead, ``--learner MODEL --all`` DAgger data (the model acts, the
expert labels); ``--ray-address local`` (or a cluster's address) runs the
attempts as Ray tasks and writes the same dataset (:mod:`agents.recording`). This module is only the
command line:
:mod:`agents.recording` records (seeding, kept episodes, DART noise), :mod:`agents.dataset`
describes the dataset's layout and reads it, and :mod:`agents.cloning` seeds a replay buffer and
clones an actor with it.
"""

from __future__ import annotations

import argparse
import sys

from agents.cli import EnvKwargsAction, signals_interrupt
from agents.distributed import RayConnectionError, TaskError, add_ray_argument
from agents.recording import DEFAULT_OUTPUT, Recording, demo_settings, record_demos
from agents.scripted import ExpertSettings
from jenga_gym.extras import exits_on_missing_extra

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m agents.demos", description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, required=True, help="episodes to keep")
    parser.add_argument("--output", default=DEFAULT_OUTPUT,
                        help=f"dataset folder, or a Minari dataset id namespace/name-vN (default {DEFAULT_OUTPUT})")
    parser.add_argument("--dataset-id", metavar="NAMESPACE/NAME-vN",
                        help="the dataset id of a dataset written to a folder (default from the folder's name: "
                             "out/demos/dart_cartesian_chain6 is jenga/dart-cartesian-chain6-v0)")
    parser.add_argument("--root", help="Minari's local store for a dataset id (default $MINARI_DATASETS_PATH "
                                       "or ~/.minari/datasets)")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments, e.g. blocks_per_episode:3 start_layers:0 reward_type:dense")
    parser.add_argument("--action-mode", choices=["cartesian", "joint"],
                        help="action mode (default: the env kwargs', else cartesian)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    parser.add_argument("--all", action="store_true", help="keep failed episodes too")
    parser.add_argument("--noise", type=float, default=0.0,
                        help="DART: largest per-episode std of the noise on executed motion actions (default 0)")
    parser.add_argument("--suction-flip", type=float, default=0.0,
                        help="DART: probability per step of inverting the executed suction command (default 0)")
    parser.add_argument("--learner", metavar="MODEL",
                        help="DAgger: this saved SB3 model acts and the expert labels every state (no --noise)")
    parser.add_argument("--takeover-after", type=int, default=0, metavar="STEPS",
                        help="DAgger: the expert acts after STEPS steps without a placement, until the next "
                             "(default 0: never)")
    parser.add_argument("--expert", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="the scripted expert's settings (agents.scripted.ExpertSettings fields, a YAML's "
                             "expert entry), e.g. grasp:continuous descent:graded (default: the tuned ones)")
    parser.add_argument("--max-attempts", type=int, help="episodes to try at most (default max(2 N, N + 20))")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing dataset")
    add_ray_argument(parser, "the attempts")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def record_from_argv(argv: list[str] | None = None) -> Recording:
    """Record as the command line ``argv`` says and print what was written (bad flags exit with 2)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    if args.max_attempts is not None and args.max_attempts < args.episodes:
        parser.error(f"--max-attempts must be >= --episodes, got {args.max_attempts}")
    try:
        expert = ExpertSettings.from_yaml(args.expert)
    except (TypeError, ValueError) as exc:
        parser.error(f"--expert: {exc}")
    try:
        # A kill by PID (a sweep being stopped) ends the recording as Ctrl-C does: its Ray runtime shut down,
        # nothing written.
        with signals_interrupt():
            rec = record_demos(args.episodes, args.env_kwargs, action_mode=args.action_mode,
                               only_success=not args.all, path_or_id=args.output, progress=not args.no_progress,
                               root=args.root, max_attempts=args.max_attempts, overwrite=args.overwrite,
                               ray_address=args.ray_address, dataset_id=args.dataset_id, expert_settings=expert,
                               **demo_settings(args))
    except KeyboardInterrupt:
        parser.exit(130, "interrupted: nothing was written\n")
    except TaskError as exc:  # an attempt raised on Ray: nothing was written
        parser.exit(1, f"error: {exc}\n")
    except (ValueError, FileExistsError, FileNotFoundError, RuntimeError, RayConnectionError) as exc:
        parser.exit(2, f"error: {exc}\n")
    kept = "successful episodes" if not args.all else "episodes"
    print(f"wrote {rec.episodes} {kept} ({rec.transitions} transitions) to {rec.path} (dataset id {rec.dataset_id})")
    print(f"recording: {rec.successes}/{rec.attempts} episodes successful ({rec.success_rate:.1%}), "
          f"seeds {args.seed}..{args.seed + rec.attempts - 1}")
    return rec


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python -m agents.demos`` / ``jenga-demos``. :return: the exit code, 0 (bad arguments exit with 2)"""
    record_from_argv(argv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
