"""jenga_gym: a 5-DOF arm builds a Jenga tower in PyBullet."""

__version__ = "0.1.0"
