"""The task ladder: every Gymnasium id of the package, generated in one loop.

Four tasks of growing length, each with a ``Joints`` variant (joint-delta actions instead of cartesian)
and a ``Dense`` one (the dense reward instead of the sparse), as ``Jenga{Task}{Joints}{Dense}-v1``:

================  ====================================================================  ======
task              an episode                                                            blocks
================  ====================================================================  ======
``Place``         the block starts in the cup 2-6 cm above its slot (``start_held=1``)  1
``PickAndPlace``  one block from the feeder onto a tower of random height               1
``Layer``         a whole layer (three blocks in a row) from a random start layer       3
``Build``         the whole tower from an empty table                                   54
================  ====================================================================  ======

``JengaTower-v0``, the id of the shipped models, is ``JengaPickAndPlace-v0`` by another name: the
environment with all its defaults. Every id takes the environment's keyword arguments over its own
(``gymnasium.make("JengaLayer-v1", start_layers=0)``). A changed default of an id gets a new version: on the
``v1`` ids a failure costs ``failure_penalty=1`` per step left. On ``v0``, where a collapse only ended the
episode, SAC + HER and PPO learned to knock the tower over. The ``v0`` ids are still registered,
as they were (:data:`LEGACY_ENV_IDS`).
"""

from __future__ import annotations

__all__ = ["ENV_ID", "TASKS", "CONTROLS", "REWARDS", "ENV_IDS", "LEGACY_ENV_IDS", "env_kwargs_of",
           "register_envs"]

ENV_ID = "JengaTower-v0"  # the environment with every default (the shipped models' id)
_ENTRY_POINT = "jenga_gym.envs.jenga_tower:JengaTowerEnv"

#: Each task's environment arguments, by its name in the ids.
TASKS: dict[str, dict] = {
    "Place": {"blocks_per_episode": 1, "start_layers": "random", "start_held": 1.0},
    "PickAndPlace": {"blocks_per_episode": 1, "start_layers": "random", "start_held": 0.0},
    "Layer": {"blocks_per_episode": 3, "start_layers": "random", "start_held": 0.0},
    "Build": {"blocks_per_episode": 54, "start_layers": 0, "start_held": 0.0},
}
CONTROLS: dict[str, dict] = {"": {"action_mode": "cartesian"}, "Joints": {"action_mode": "joint"}}
#: Each reward's name in the ids, and its environment arguments.
REWARDS: dict[str, dict] = {"": {"reward_type": "sparse"}, "Dense": {"reward_type": "dense"}}
_VERSION = 1  # v1: a failed episode costs 1 per step left; v0 (LEGACY_ENV_IDS): it only ended the episode
_FAILURE_PENALTY = {"failure_penalty": 1.0}

_LADDER: dict[str, dict] = {
    f"Jenga{task}{control}{reward}-v{_VERSION}": {**task_kwargs, **control_kwargs, **reward_kwargs,
                                                   **_FAILURE_PENALTY}
    for task, task_kwargs in TASKS.items()
    for control, control_kwargs in CONTROLS.items()
    for reward, reward_kwargs in REWARDS.items()
}
_LEGACY: dict[str, dict] = {
    env_id.replace(f"-v{_VERSION}", "-v0"): {k: v for k, v in kwargs.items() if k not in _FAILURE_PENALTY}
    for env_id, kwargs in _LADDER.items()
}
_IDS: dict[str, dict] = {ENV_ID: {}, **_LADDER}
#: Every current id: ``JengaTower-v0`` first, then the ladder, task by task.
ENV_IDS: tuple[str, ...] = tuple(_IDS)
#: The ladder's first version, registered as it was for the results made with it.
LEGACY_ENV_IDS: tuple[str, ...] = tuple(_LEGACY)


def env_kwargs_of(env_id: str) -> dict:
    """The environment arguments an id of :data:`ENV_IDS` sets (``{}`` for ``JengaTower-v0``: every default)."""
    ids = {**_IDS, **_LEGACY}
    if env_id not in ids:
        raise ValueError(f"{env_id!r} is not an id of jenga_gym; the ids are {', '.join(ENV_IDS)}")
    return dict(ids[env_id])


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS` with Gymnasium (a second call does nothing)."""
    import gymnasium  # here: `import jenga_gym.kinematics` alone stays free of Gymnasium

    for env_id, kwargs in {**_IDS, **_LEGACY}.items():
        if env_id not in gymnasium.registry:
            # No fixed TimeLimit: the environment truncates itself after steps_per_block (200 by
            # default) steps per block, so the limit scales with blocks_per_episode.
            gymnasium.register(id=env_id, entry_point=_ENTRY_POINT, kwargs=kwargs)
