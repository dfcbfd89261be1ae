"""Gymnasium environments of jenga_gym."""

from jenga_gym.envs.jenga_tower import ACTION_SCALES, OBSERVATION_LAYOUT, JengaTowerEnv, obs_field

__all__ = ["JengaTowerEnv", "OBSERVATION_LAYOUT", "ACTION_SCALES", "obs_field"]
