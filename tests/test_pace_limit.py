"""bench/pace_limit.py: the servo-limited floor of steps per block (pure kinematics, no simulation)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))
import pace_limit  # noqa: E402

from jenga_gym.kinematics import ArmSpec  # noqa: E402
from jenga_gym.sim.scene import FeederConfig  # noqa: E402
from jenga_gym.tower import TowerLayout  # noqa: E402


def test_rest_to_rest_time_is_a_triangle_then_a_trapezoid():
    v, a = np.array([2.0]), 12.0
    # 0.2 rad never reaches 2 rad/s (that takes 1/3 rad): 2 sqrt(d / a).
    assert pace_limit.rest_to_rest_time(np.array([0.2]), v, a) == pytest.approx(2 * np.sqrt(0.2 / 12))
    # 1 rad: 1/6 s up, 1/6 s down (1/3 rad together), 2/3 rad at 2 rad/s.
    assert pace_limit.rest_to_rest_time(np.array([-1.0]), v, a) == pytest.approx(1 / 3 + (2 / 3) / 2)
    # Both forms agree where the speed limit is just reached.
    edge = np.array([v[0] ** 2 / a])
    assert pace_limit.rest_to_rest_time(edge, v, a) == pytest.approx(2 * np.sqrt(edge[0] / a))


def test_the_floor_of_every_block_is_positive_and_the_slowest_joint_sets_a_leg():
    bounds = np.asarray(pace_limit.cycle_bounds(ArmSpec(), TowerLayout(), FeederConfig()))
    assert bounds.shape == (54,) and np.all(bounds > 0.5) and np.all(bounds < 3.0)
    q0, q1 = np.zeros(5), np.array([0.0, 0.0, 0.0, 0.0, 1.0])
    assert pace_limit.leg_time(q0, q1, np.asarray(ArmSpec().velocity_limits), 12.0) == pytest.approx(
        pace_limit.rest_to_rest_time(np.array([1.0]), np.array([3.0]), 12.0)[0])
    # Faster servos lower the floor.
    fast = ArmSpec(velocity_limits=(4.0, 4.0, 4.0, 6.0, 6.0))
    assert np.mean(pace_limit.cycle_bounds(fast, TowerLayout(), FeederConfig())) < bounds.mean()


def test_the_cartesian_floor_is_at_least_the_servo_floor_and_grows_with_a_smaller_action_step(monkeypatch):
    args = (ArmSpec(), TowerLayout(), FeederConfig())
    cartesian = pace_limit.cartesian_cycle_steps(*args)
    servo = np.ceil(np.asarray(pace_limit.cycle_bounds(*args)) * pace_limit.CONTROL_HZ) + 2
    assert cartesian.shape == (54,) and np.all(cartesian >= servo - 1)  # per leg rounding: at most 1 step apart
    assert cartesian.mean() > servo.mean()  # 15 mm per axis per step binds before the servos do
    monkeypatch.setitem(pace_limit.ACTION_SCALES, "cartesian", pace_limit.ACTION_SCALES["cartesian"] / 2)
    assert pace_limit.cartesian_cycle_steps(*args).mean() > 1.8 * cartesian.mean()
