"""jenga_gym: a 5-DOF arm builds a Jenga tower in PyBullet.

Importing the package registers ``JengaTower-v0`` (without importing PyBullet);
``gymnasium.make("jenga_gym:JengaTower-v0")`` imports the package for you.
"""

__all__ = ["ENV_ID", "register_envs", "__version__"]

__version__ = "0.1.0"

ENV_ID = "JengaTower-v0"  # the environment's Gymnasium id


def register_envs() -> None:
    """Register ``ENV_ID`` with Gymnasium (once; a second call does nothing)."""
    import gymnasium  # here: `import jenga_gym` alone (kinematics, tower) stays free of Gymnasium

    if ENV_ID not in gymnasium.registry:
        # No fixed TimeLimit: the environment truncates itself after steps_per_block (200 by
        # default) steps per block, so the limit scales with blocks_per_episode.
        gymnasium.register(id=ENV_ID, entry_point="jenga_gym.envs.jenga_tower:JengaTowerEnv")


register_envs()
