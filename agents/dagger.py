"""DAgger rounds after behaviour cloning: the clone builds, the expert labels what it saw, the clone learns again.

A training run whose YAML has a ``dagger:`` entry (:class:`DaggerSettings`) clones its demonstrations as
before, then, for each round: the current policy acts in ``episodes`` episodes (whole 54-block builds by
default) while the scripted expert labels every state it visits (:func:`agents.recording.record_demos` with a
learner, Ross et al. 2011); those episodes join the pool, and the actor is cloned again on the whole pool for
``epochs`` epochs: from fresh initial weights (``refit: fresh``, the default, as DAgger trains each round's
policy on the aggregate), or from its current ones (``continue``). With ``takeover_after`` N the expert acts
whenever the policy has placed nothing for N steps, until the next placement
(:class:`agents.recording.LearnerActs`): a stalled build then adds N steps of its stall to the pool and goes
on, instead of repeating one state until its time runs out. The learner's environment steps count as the
run's online steps, so the periodic evaluation's curve reads "clone at 0, after round r at its steps".

A whole build's success hangs on every one of 54 placements, so each refit is a new draw of the policy: one
refit can lose most of the builds its predecessor completed. With ``accept: better`` the refit policy first
builds ``episodes`` episodes of its own (seeds of their own, labelled by the expert like every DAgger
episode, and pooled for the next refit), and replaces the round's policy only if it completes at least as
many of them with no step of the expert's as the round's policy completed of its builds (a takeover rescues
a stall, so a rescued build does not count), and on a tie, if the expert acted no more often in its builds;
otherwise the round's policy is kept, weights and all. The evaluation after the round then sees the policy
kept.

Each round's dataset and the learner that made it are kept in the run folder, ``dagger/round_<r>/`` and
``dagger/learner_<r>.zip`` (with ``accept: better`` also the refit's builds and the refit, ``dagger/check_<r>/``
and ``dagger/check_<r>.zip``), and ``dagger/progress.yml`` lists the rounds done: a resumed run reuses them
and goes on with the next round.

A camera policy (an image-only ``obs_mode``) builds its rounds' episodes with the state beside its images
(``obs_mode="state+rgbd"``): it acts on its part of each observation
(:class:`agents.policies.CutObservationPolicy`), the expert labels from the state, and each refit fits the
policy's auxiliary head, if it has one, to the state as the first cloning did.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from agents.cli import check_int_setting, settings_from_yaml
from agents.runs import DAGGER, PROGRESS, save_model, write_yaml
from jenga_gym.envs.jenga_tower import IMAGE_ONLY_MODES
from jenga_gym.validation import is_number_in

__all__ = ["DaggerSettings", "REFITS", "ACCEPTS", "rounds_done", "dagger_round", "labelled_env_kwargs",
           "round_datasets", "actor_weights", "restore_actor"]

# Reset seeds of DAgger episodes: away from the evaluations' (0..., 10 000 + ...) and the shipped recordings'.
_SEED_PER_TRAINING_SEED = 10_000
_SEED_PER_ROUND = 1_000
REFITS = ("fresh", "continue")
ACCEPTS = ("always", "better")
_CHECK_SEED_OFFSET = _SEED_PER_ROUND // 2  # the refit's own builds: seeds after the round's learner's


@dataclass(frozen=True)
class DaggerSettings:
    """The YAML's ``dagger: {rounds, episodes, env_kwargs, epochs, refit, learning_rate, accept, takeover_after,
    seed}``.

    :param rounds: DAgger rounds after the first clone (0: none)
    :param episodes: episodes the policy acts in per round
    :param env_kwargs: their environment arguments over the training's (default whole builds: 54 blocks from
        layer 0, nothing held at the start)
    :param epochs: cloning epochs on the pooled data after each round
    :param refit: ``"fresh"``: each round clones from newly initialised actor weights; ``"continue"``: from
        the current ones
    :param learning_rate: the refit's first learning rate (Adam; it steps down to 1/3 and 1/10 as cloning's
        does). Cloning's 1e-3 redraws a converged actor within a few epochs; a continued refit at 1e-4 moves
        it less
    :param accept: ``"always"``: each refit replaces the policy; ``"better"``: only if its own ``episodes``
        builds complete at least as many with no help as the round's policy completed, and on a tie needed
        the expert no more often (module docstring)
    :param takeover_after: steps without a placement after which the expert acts until the next placement
        (0: never)
    :param seed: reset seed of round 0's first episode for training seed 0; training seed ``s``, round ``r``,
        episode ``i`` uses ``seed + 10 000 s + 1 000 r + i`` (the refit's own builds, ``accept: better``:
        ``... + 500 + i``)
    """

    rounds: int = 0
    episodes: int = 10
    env_kwargs: dict = field(default_factory=lambda: {"blocks_per_episode": 54, "start_layers": 0,
                                                      "start_held": 0.0})
    epochs: int = 10
    refit: str = "fresh"
    learning_rate: float = 1e-3
    accept: str = "always"
    takeover_after: int = 0
    seed: int = 300_000

    def __post_init__(self) -> None:
        for name, low, high in (("rounds", 0, 100), ("episodes", 1, 10_000), ("epochs", 1, 1_000),
                                ("takeover_after", 0, 100_000), ("seed", 0, 2**31 - 1)):
            check_int_setting("dagger", name, getattr(self, name), low, high)
        if not is_number_in(self.learning_rate, 1e-6, 1e-1):
            raise ValueError(f"dagger.learning_rate must be a number in [1e-06, 0.1], got {self.learning_rate!r}")
        if self.refit not in REFITS:
            raise ValueError(f"dagger.refit must be one of {', '.join(REFITS)}, got {self.refit!r}")
        if self.accept not in ACCEPTS:
            raise ValueError(f"dagger.accept must be one of {', '.join(ACCEPTS)}, got {self.accept!r}")
        if self.accept == "better":  # the refit's own builds take the second half of the round's seeds
            check_int_setting("dagger", "episodes", self.episodes, 1, _CHECK_SEED_OFFSET)
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"dagger.env_kwargs must be a mapping, got {self.env_kwargs!r}")

    @classmethod
    def from_yaml(cls, entry: dict | None) -> DaggerSettings:
        """From the YAML's ``dagger:`` entry (absent: no rounds)."""
        return settings_from_yaml(cls, entry, "dagger")

    def first_seed(self, training_seed: int, round_index: int) -> int:
        """Reset seed of the first episode of round ``round_index`` of training seed ``training_seed``."""
        return self.seed + _SEED_PER_TRAINING_SEED * training_seed + _SEED_PER_ROUND * round_index

    def check_seed(self, training_seed: int, round_index: int) -> int:
        """Reset seed of the first of the refit's own builds in that round (``accept: better``)."""
        return self.first_seed(training_seed, round_index) + _CHECK_SEED_OFFSET


def rounds_done(run: Path) -> list[dict[str, Any]]:
    """The rounds a run has finished, as ``dagger/progress.yml`` lists them (none: ``[]``)."""
    import yaml

    path = Path(run) / DAGGER / PROGRESS
    return list(yaml.safe_load(path.read_text()).get("rounds", [])) if path.exists() else []


def _round_paths(run: Path, round_index: int) -> tuple[Path, Path]:
    """Where a round's datasets go: its learner's builds, and the refit's own (``accept: better``)."""
    folder = Path(run) / DAGGER
    return folder / f"round_{round_index}", folder / f"check_{round_index}"


def round_datasets(run: Path, round_index: int) -> list[Path]:
    """The datasets a finished round added to the pool: its learner's builds, and the refit's own if recorded."""
    return [path for path in _round_paths(run, round_index) if path.exists()]


def _expert_acted(episode):
    """Per step, whether the expert acted (``takeover_after``): its executed action is its own label."""
    import numpy as np

    return np.all(episode.actions == episode.infos["expert_action"][1:], axis=-1)


def _expert_steps(episodes: list) -> int:
    """Steps where the expert acted, over the episodes."""
    return int(sum(_expert_acted(ep).sum() for ep in episodes))


def _unaided(episodes: list) -> tuple[int, int]:
    """How well a policy built on its own, best first when compared: (episodes completed with no step of the
    expert's, minus the expert's steps). A takeover rescues a stall, so a rescued build does not count; a
    build slower than ``takeover_after`` at one block counts as rescued too, so ties are common, and then
    the policy the expert helped less wins."""
    completed = sum(bool(ep.infos["is_success"][-1]) and not _expert_acted(ep).any() for ep in episodes)
    return completed, -_expert_steps(episodes)


def actor_weights(model) -> dict[str, Any]:
    """A copy of the actor's weights, as a round changes them (:func:`restore_actor`)."""
    return {k: v.clone() for k, v in model.policy.actor.state_dict().items()}


def restore_actor(model, weights: dict[str, Any]) -> None:
    """Put back the actor's ``weights`` (:func:`actor_weights`), and into TD3's target actor, which cloning keeps
    equal to the actor."""
    model.policy.actor.load_state_dict(weights)
    if getattr(model, "actor_target", None) is not None:
        model.actor_target.load_state_dict(weights)


def labelled_env_kwargs(env_kwargs: dict, round_kwargs: dict) -> dict:
    """The environment of a round's episodes: the training's, with the round's ``env_kwargs`` over it, and the
    state beside the images when the policy sees only images (the labelling expert reads the state)."""
    merged = {**env_kwargs, **round_kwargs}
    if merged.get("obs_mode") in IMAGE_ONLY_MODES:
        merged["obs_mode"] = "state+rgbd"
    return merged


def dagger_round(model, pool: list, settings: DaggerSettings, round_index: int, run: Path, env_kwargs: dict,
                 training_seed: int, ray_address: str | None = None, progress: bool = True,
                 expert_settings=None, suction_loss: str = "mse") -> dict[str, Any]:
    """One round: ``model`` acts, the expert labels, ``pool`` (Minari episodes) grows by the round's episodes, and
    the actor is cloned on the pool (with ``accept: better``, kept only if its own builds do as well). The
    model's ``num_timesteps`` grows by the learner's steps (the refit's own builds included).

    :param pool: the episodes cloned so far (demonstrations and earlier rounds), as recorded (a camera policy's
        with the state: they are cut to what it sees, :func:`agents.dataset.fit_observations`); extended in place
    :param run: the run folder (the round's files go to ``run/dagger/``)
    :param env_kwargs: the training's environment arguments (the round's ``env_kwargs`` go over them)
    :param expert_settings: of the labelling expert (:class:`agents.scripted.ExpertSettings`; None: the defaults)
    :param suction_loss: how the refit fits the suction command (:data:`agents.cloning.SUCTION_LOSSES`)
    :return: the round's record, also appended to ``dagger/progress.yml``
    """
    from agents.cloning import auxiliary_labels, clone_actions, demo_labels, reinitialise_actor  # torch
    from agents.dataset import fit_observations, load_demos, to_transitions
    from agents.recording import record_demos

    folder = Path(run) / DAGGER
    folder.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()

    def builds(learner_name: str, dataset: Path, seed: int):
        """``model`` (saved as ``dagger/<learner_name>.zip``) acts in the round's episodes, the expert labelling."""
        learner = folder / f"{learner_name}.zip"
        save_model(model, learner, with_buffer=False)
        recording = record_demos(settings.episodes, labelled_env_kwargs(env_kwargs, settings.env_kwargs), seed=seed,
                                 only_success=False, path_or_id=dataset, progress=progress, learner=str(learner),
                                 ray_address=ray_address, overwrite=True, takeover_after=settings.takeover_after,
                                 expert_settings=expert_settings)
        episodes = load_demos(str(dataset))
        pool.extend(episodes)
        model.num_timesteps += recording.transitions
        return recording, episodes

    round_data, check_data = _round_paths(run, round_index)
    recording, episodes = builds(f"learner_{round_index}", round_data,
                                 settings.first_seed(training_seed, round_index))
    # A camera policy's pool holds the state too: the expert labelled from it, the auxiliary head's targets
    # come from it, and the actor is fitted to the part it sees.
    auxiliary = auxiliary_labels(model, pool)
    data = to_transitions(fit_observations(pool, model.observation_space), next_observations=False)
    checked = settings.accept == "better"
    before = actor_weights(model) if checked else None
    seed = training_seed + 1 + round_index
    if settings.refit == "fresh":
        reinitialise_actor(model, seed)
    losses = clone_actions(model, data["observation"], demo_labels(data), epochs=settings.epochs,
                           learning_rate=settings.learning_rate, seed=seed, auxiliary=auxiliary, progress=progress,
                           suction_loss=suction_loss)
    record = {"round": round_index, "episodes": recording.episodes, "learner_steps": recording.transitions,
              "learner_success": round(recording.success_rate, 4),
              "expert_steps": _expert_steps(episodes), "pool_transitions": int(len(data["action"])),
              "loss": [round(losses[0], 5), round(losses[-1], 5)]}
    verdict = ""
    if checked:
        check, check_episodes = builds(f"check_{round_index}", check_data,
                                       settings.check_seed(training_seed, round_index))
        score, check_score = _unaided(episodes), _unaided(check_episodes)
        kept = check_score >= score
        if not kept:  # the round's policy stays, weights and all (TD3's target actor with it)
            restore_actor(model, before)
        record.update(completed_alone=score[0], check_steps=check.transitions, check_completed_alone=check_score[0],
                      check_expert_steps=-check_score[1], refit_kept=kept)
        verdict = (f"; the round's policy completed {score[0]}/{len(episodes)} builds with no help ({-score[1]} "
                   f"expert steps), the refit {check_score[0]}/{len(check_episodes)} of its own ({-check_score[1]}), "
                   f"so it {'replaces' if kept else 'does not replace'} the round's policy")
    record.update(num_timesteps=int(model.num_timesteps), wall_seconds=round(time.perf_counter() - start, 1))
    write_yaml(folder / PROGRESS, {"rounds": [*rounds_done(run), record]}, sort_keys=False)
    helped = f", {record['expert_steps']} of them the expert's" if settings.takeover_after else ""
    print(f"[dagger] round {round_index}: {recording.successes}/{recording.attempts} episodes completed "
          f"({recording.transitions} steps{helped}; the expert labelled every state); cloned "
          f"{'afresh' if settings.refit == 'fresh' else 'further'} on {len(data['action'])} transitions for "
          f"{settings.epochs} epochs (loss {losses[0]:.4f} -> {losses[-1]:.4f}){verdict}", flush=True)
    return record
