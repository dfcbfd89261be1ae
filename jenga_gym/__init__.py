"""jenga_gym: a 5-DOF arm builds a Jenga tower in PyBullet.

Importing the package registers its Gymnasium ids (``ENV_IDS``: ``JengaTower-v0`` and the task ladder of
:mod:`jenga_gym.registration`) without importing PyBullet; ``gymnasium.make("jenga_gym:JengaLayer-v1")``
imports the package for you.
"""

from jenga_gym.registration import ENV_ID, ENV_IDS, register_envs

__all__ = ["ENV_ID", "ENV_IDS", "register_envs", "__version__"]

__version__ = "0.1.0"

register_envs()
