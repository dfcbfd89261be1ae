"""Gymnasium environments of jenga_gym."""

from jenga_gym.envs.jenga_tower import ACTION_SCALES, OBSERVATION_LAYOUT, OBSERVATION_SLICES, JengaTowerEnv, obs_field

__all__ = ["JengaTowerEnv", "OBSERVATION_LAYOUT", "OBSERVATION_SLICES", "ACTION_SCALES", "obs_field"]
