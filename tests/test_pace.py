"""The pace limit (jenga_gym.pace): the bang-bang move time, the bound against the simulator's servo
planner and the scripted expert, and its errors."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from agents.rollout import run_episode
from agents.scripted import ScriptedExpert
from jenga_gym.envs.controllers import ACTION_SCALES
from jenga_gym.kinematics import ArmSpec, UnreachableError
from jenga_gym.pace import move_time, pace_limit
from jenga_gym.sim.arm import SERVO_ACCELERATION, Arm
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.tower import TowerLayout


def test_move_time_is_a_triangle_when_short_and_a_trapezoid_when_long():
    # v^2 / a = 1/3 rad: below it the joint never reaches full speed.
    assert move_time(0.12, 2.0, 12.0) == pytest.approx(2.0 * math.sqrt(0.01))
    assert move_time(-1.0, 2.0, 12.0) == pytest.approx(0.5 + 2.0 / 12.0)
    assert move_time(1.0 / 3.0, 2.0, 12.0) == pytest.approx(2.0 * math.sqrt(1.0 / 36.0))  # both formulas meet
    assert np.allclose(move_time([0.0, 1.0], [2.0, 3.0], 12.0), [0.0, 1.0 / 3.0 + 0.25])


@pytest.mark.parametrize("turn", [0.05, 0.4, 1.5])
def test_the_simulated_servo_never_beats_the_move_time(turn):
    """Arm.plan_substeps (the servos' setpoint, no PyBullet call) from rest to a goal: at least move_time."""
    physics = PhysicsConfig()
    arm = Arm(world=None)
    arm.setpoint, arm.setpoint_velocity = np.zeros(5), np.zeros(5)
    arm.set_goal(np.array([turn, 0.0, 0.0, 0.0, 0.0]))
    steps = 0
    while not (np.allclose(arm.setpoint, arm.goal, atol=1e-6) and np.allclose(arm.setpoint_velocity, 0, atol=1e-6)):
        arm.plan_substeps(physics.substeps, physics.time_step)
        steps += 1
        assert steps < 500
    bound = float(move_time(turn, ArmSpec().velocity_limits[0], SERVO_ACCELERATION))
    assert steps * physics.control_dt >= bound - 1e-9
    if turn > 1.0:  # on the long moves a build is made of, the bound is close (the planner's tail creeps)
        assert steps * physics.control_dt < 1.25 * bound + physics.control_dt


def test_each_action_mode_only_adds_to_the_servo_bound(monkeypatch):
    servo, cartesian, joint = (pace_limit(action_mode=m) for m in (None, "cartesian", "joint"))
    assert len(servo.cycle_steps) == TowerLayout().n_blocks
    for mode in (cartesian, joint):
        assert all(m >= s for m, s in zip(mode.cycle_steps, servo.cycle_steps, strict=True))
    assert cartesian.steps_per_block == pytest.approx(np.mean(cartesian.cycle_steps))
    assert cartesian.seconds_per_block == pytest.approx(cartesian.steps_per_block / 24.0)
    # The expert builds at about 110 steps per block; the bound must leave it room, and be no triviality.
    assert 20.0 < servo.steps_per_block < cartesian.steps_per_block < 80.0
    # Faster servos lower the servos' floor; a smaller action step raises the cartesian one.
    fast = ArmSpec(velocity_limits=(4.0, 4.0, 4.0, 6.0, 6.0))
    assert pace_limit(fast, action_mode=None).steps_per_block < servo.steps_per_block
    monkeypatch.setitem(ACTION_SCALES, "cartesian", ACTION_SCALES["cartesian"] / 2)
    assert pace_limit(action_mode="cartesian").steps_per_block > 1.8 * cartesian.steps_per_block


@pytest.mark.parametrize("mode", ["cartesian", "joint"])
def test_the_expert_places_a_first_block_no_faster_than_the_bound(mode):
    env = gym.make("JengaTower-v0", action_mode=mode, start_layers=0, blocks_per_episode=1)
    try:
        result = run_episode(ScriptedExpert.for_env(env), env, seed=3, options=None)
    finally:
        env.close()
    assert result.success
    bound = pace_limit(action_mode=mode).cycle_steps[0]
    assert bound <= result.steps, (bound, result.steps)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="action_mode must be one of .* got 'polar'"):
        pace_limit(action_mode="polar")
    with pytest.raises(ValueError, match=r"acceleration must be a positive number \(rad/s\^2\), got -1"):
        pace_limit(acceleration=-1.0)
    with pytest.raises(UnreachableError, match="the pace limit needs the slot 0 pose"):
        pace_limit(layout=TowerLayout(center=(0.9, 0.9)))
