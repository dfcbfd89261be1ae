"""Tests of the PyBullet layer (jenga_gym/sim): physics settings, the arm's servos, the suction cup,
and the honesty of freezing the lower tower."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pybullet as p
import pytest

import jenga_gym.sim
from jenga_gym.envs import jenga_tower
from jenga_gym.envs.jenga_tower import JengaTowerEnv
from jenga_gym.kinematics import ArmSpec, inverse_kinematics
from jenga_gym.sim import FeederConfig, JengaScene, PhysicsConfig
from jenga_gym.tower import TowerLayout

SPEC = ArmSpec()
LAYOUT = TowerLayout()
HOME = inverse_kinematics(jenga_tower.HOME_TOOL, None)
H = LAYOUT.block.height
BLOCK_MASS = LAYOUT.block.mass


# --------------------------------------------------------------------------- helpers


def new_scene(built: int = 0, physics: PhysicsConfig | None = None, seed: int = 0, feeder: FeederConfig | None = None):
    scene = JengaScene(physics=physics or PhysicsConfig(), feeder=feeder)
    rng = np.random.default_rng(seed)
    scene.reset(rng, built, HOME)
    return scene, rng


def tool(scene) -> np.ndarray:
    return scene.arm.tool_pose()[0]


def drive(scene, target, suction: bool, max_steps: int = 150, stop_when_held: bool = False, tol: float = 5e-4) -> int:
    """Servo the tool (pointing down) to ``target``; stop when it is there and still. :return: steps taken"""
    q = inverse_kinematics(tuple(float(v) for v in target), None)
    for k in range(1, max_steps + 1):
        scene.step(q, suction)
        if stop_when_held and scene.suction.held is not None:
            return k
        if np.linalg.norm(tool(scene) - target) < tol and np.abs(scene.arm.joint_state()[1]).max() < 0.01:
            return k
    return max_steps


def block_position(scene, index: int) -> np.ndarray:
    return scene.blocks.poses()[0][index]


def pick(scene, index: int) -> None:
    """Hover over a flat block, then go down onto its top face with the vacuum on."""
    top = block_position(scene, index) + [0, 0, H / 2]
    drive(scene, top + [0, 0, 0.04], False)
    drive(scene, top + [0, 0, -0.004], True, max_steps=60, stop_when_held=True)
    assert scene.suction.held == index


def body_mass(scene, index: int) -> float:
    return p.getDynamicsInfo(scene.blocks.bodies[index], -1, physicsClientId=scene.world.client)[0]


# --------------------------------------------------------------------------- PhysicsConfig


def test_default_physics_config():
    cfg = PhysicsConfig()
    assert cfg.time_step == pytest.approx(1 / 480)
    assert cfg.solver_iterations == 50 and cfg.dynamic_layers == 2 and cfg.sleeping
    assert cfg.substeps == 20
    assert cfg.control_dt == pytest.approx(1 / 24)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.time_step = 0.01


@pytest.mark.parametrize(
    "kwargs, substeps",
    [({"time_step": 1 / 1000}, 42), ({"time_step": 1 / 240}, 10), ({"control_frequency": 48.0}, 10),
     ({"control_frequency": 240.0}, 2), ({"time_step": 1 / 1000, "control_frequency": 1.0}, 1000)],
)
def test_substeps_and_control_dt(kwargs, substeps):
    cfg = PhysicsConfig(**kwargs)
    assert cfg.substeps == substeps
    assert cfg.control_dt == pytest.approx(substeps * cfg.time_step)
    assert cfg.control_dt == pytest.approx(1 / cfg.control_frequency, rel=0.02)


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"time_step": 1 / 200}, "time_step"), ({"time_step": 1e-5}, "time_step"),
        ({"time_step": float("nan")}, "time_step"),
        ({"solver_iterations": 0}, "solver_iterations"), ({"solver_iterations": 501}, "solver_iterations"),
        ({"solver_iterations": 50.0}, "solver_iterations"),
        ({"control_frequency": 0.5}, "control_frequency"), ({"control_frequency": 241.0}, "control_frequency"),
        ({"control_frequency": float("inf")}, "control_frequency"),
        ({"block_friction": 0.01}, "block_friction"), ({"block_friction": 3.0}, "block_friction"),
        ({"dynamic_layers": 0}, "dynamic_layers"), ({"dynamic_layers": 1.5}, "dynamic_layers"),
        ({"gravity": -9.81}, "gravity"), ({"gravity": 30.0}, "gravity"),
    ],
)
def test_physics_config_validation(kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        PhysicsConfig(**kwargs)


def test_physics_presets():
    fast, full, precise = (PhysicsConfig.preset(n) for n in ("fast", "full", "precise"))
    assert fast == PhysicsConfig()
    assert fast.dynamic_layers == 2
    assert full.dynamic_layers is None and full.time_step == fast.time_step
    assert precise.dynamic_layers is None and precise.time_step == pytest.approx(1 / 1000)
    assert precise.control_dt == pytest.approx(1 / 24, rel=0.01)
    with pytest.raises(ValueError, match=r"one of \['fast', 'full', 'precise'\]"):
        PhysicsConfig.preset("turbo")


def test_env_uses_the_preset():
    env = JengaTowerEnv(physics="full")
    assert env.scene.physics.dynamic_layers is None
    env.close()
    custom = PhysicsConfig(solver_iterations=30)
    env = JengaTowerEnv(physics=custom)
    assert env.scene.physics is custom
    env.close()
    # A dict of fields, as JSON env_kwargs give, is the same config.
    env = JengaTowerEnv(physics={"solver_iterations": 30})
    assert env.scene.physics == custom
    env.close()
    with pytest.raises(ValueError, match="physics has no field 'solver'"):
        JengaTowerEnv(physics={"solver": 30})


def test_feeder_config_validation():
    FeederConfig(jitter_xy=0.0, jitter_yaw=0.0)
    with pytest.raises(ValueError, match="jitter_xy"):
        FeederConfig(jitter_xy=0.031)
    with pytest.raises(ValueError, match="jitter_yaw"):
        FeederConfig(jitter_yaw=math.radians(46))
    with pytest.raises(ValueError, match="position"):
        FeederConfig(position=(0.1, float("nan")))
    with pytest.raises(ValueError, match="position"):
        FeederConfig(position=(0.1, 0.2, 0.3))
    with pytest.raises(ValueError, match="yaw must be a finite angle"):
        FeederConfig(yaw=float("inf"))
    for bad in ("0.01", True, None):
        with pytest.raises(ValueError, match="jitter_xy"):
            FeederConfig(jitter_xy=bad)
    # A position from JSON is a list: it becomes a tuple, so the config stays hashable.
    config = FeederConfig(position=[-0.2, 0.3])
    assert config.position == (-0.2, 0.3) and hash(config) == hash(FeederConfig(position=(-0.2, 0.3)))


def test_sim_package_exports():
    for name in jenga_gym.sim.__all__:
        assert getattr(jenga_gym.sim, name).__module__.startswith("jenga_gym.sim."), name
    assert {"PhysicsConfig", "FeederConfig", "JengaScene"} <= set(jenga_gym.sim.__all__)


def test_rest_speed_is_a_scene_parameter(monkeypatch):
    with pytest.raises(ValueError, match="rest_speed must be in"):
        JengaScene(rest_speed=0.0)
    # A block sliding at 10 mm/s rests for a scene with a 20 mm/s rest speed, not for 5 mm/s.
    for rest_speed, at_rest in ((0.005, False), (0.02, True)):
        scene = JengaScene(physics=PhysicsConfig(), rest_speed=rest_speed)
        try:
            scene.reset(np.random.default_rng(0), 0, HOME)
            b = scene.present_block(np.random.default_rng(0))
            p.resetBaseVelocity(scene.blocks.bodies[b], (0.01, 0.0, 0.0), (0.0, 0.0, 0.0),
                                physicsClientId=scene.world.client)
            assert scene.all_at_rest() is at_rest
        finally:
            scene.close()
    # The environment hands the scene its success definition's rest speed.
    monkeypatch.setattr(jenga_tower, "CRITERIA", dataclasses.replace(jenga_tower.CRITERIA, rest_speed=0.0125))
    env = JengaTowerEnv()
    try:
        assert env.scene.rest_speed == 0.0125
    finally:
        env.close()


def test_world_physics_parameters():
    scene, _ = new_scene(physics=PhysicsConfig(time_step=1 / 600, solver_iterations=40))
    try:
        params = p.getPhysicsEngineParameters(physicsClientId=scene.world.client)
        assert params["fixedTimeStep"] == pytest.approx(1 / 600)
        assert params["numSolverIterations"] == 40
        assert params["gravityAccelerationZ"] == pytest.approx(-9.81)
        scene.step(HOME, False)
        assert scene.world.sim_time == pytest.approx(scene.physics.control_dt)
    finally:
        scene.close()


def test_scene_reset_rejects_bad_block_count():
    scene = JengaScene()
    try:
        with pytest.raises(ValueError, match="built_blocks"):
            scene.reset(np.random.default_rng(0), 55, HOME)
    finally:
        scene.close()


@pytest.mark.parametrize("keep_world", [True, False])
def test_pybullet_counts_every_body_after_a_reset(keep_world):
    """The pre-built layers are made in one batched call; PyBullet's client still knows every body:
    the arm, the table, the 12 blocks of 4 layers and the feeder's block (the second reset of a kept
    world removes and remakes them)."""
    env = JengaTowerEnv(start_layers=4, physics={"keep_world": keep_world})
    try:
        scene = env.scene
        c = scene.world.client
        for seed in (0, 1):
            env.reset(seed=seed)
            bodies = {scene.arm.body, scene.world.table, *scene.blocks.bodies}
            assert len(bodies) == 1 + 1 + 12 + 1
            assert p.getNumBodies(physicsClientId=c) == len(bodies)
            assert {p.getBodyUniqueId(i, physicsClientId=c) for i in range(len(bodies))} == bodies
    finally:
        env.close()


# --------------------------------------------------------------------------- suction


def test_vacuum_far_from_blocks_holds_nothing():
    scene, rng = new_scene()
    try:
        b = scene.present_block(rng)
        drive(scene, np.array([-0.05, 0.2, 0.15]), True)
        assert scene.suction.held is None
        # Pressing the cup on the table with the vacuum on seals nothing either.
        drive(scene, np.array([-0.1, 0.2, 0.0]), True, max_steps=60)
        assert tool(scene)[2] < 0.003
        # The vacuum stays on with nothing held (the observation's suction_on_held, [1, 0]).
        assert scene.suction.on and scene.suction.held is None
        assert block_position(scene, b)[2] == pytest.approx(H / 2, abs=5e-4)
    finally:
        scene.close()


def test_touching_a_block_with_the_vacuum_off_holds_nothing():
    scene, rng = new_scene()
    try:
        b = scene.present_block(rng)
        top = block_position(scene, b) + [0, 0, H / 2]
        drive(scene, top + [0, 0, 0.04], False)
        drive(scene, top + [0, 0, -0.004], False, max_steps=40)
        assert p.getContactPoints(bodyA=scene.arm.body, bodyB=scene.blocks.bodies[b],
                                  physicsClientId=scene.world.client)
        assert scene.suction.held is None
        drive(scene, top + [0, 0, 0.05], False)
        assert block_position(scene, b)[2] == pytest.approx(H / 2, abs=5e-4)
    finally:
        scene.close()


def test_pick_carry_release():
    scene, rng = new_scene()
    try:
        b = scene.present_block(rng)
        start = block_position(scene, b).copy()
        top = start + [0, 0, H / 2]
        drive(scene, top + [0, 0, 0.04], True)
        assert scene.suction.held is None  # vacuum on just above the block: not yet
        drive(scene, top + [0, 0, -0.004], True, max_steps=60, stop_when_held=True)
        assert scene.suction.on and scene.suction.held == b  # suction_on_held [1, 1]
        offset = block_position(scene, b) - tool(scene)
        assert np.hypot(*offset[:2]) < 0.002  # sealed near the centre of the top face
        # Carried: the block follows the tool up and across. (The offset above was read while the cup
        # pressed into the block; carried, it hangs where the seal was made, about 1 mm lower.)
        for target in (top + [0, 0, 0.08], top + [0.06, 0.05, 0.10], top + [0.06, 0.05, 0.03]):
            drive(scene, target, True)
            assert scene.suction.held == b
            np.testing.assert_allclose(block_position(scene, b) - tool(scene), offset, atol=1.5e-3)
        assert np.linalg.norm(block_position(scene, b) - start) > 0.07
        # Released: it drops onto the table and stays there when the tool leaves.
        held_at = block_position(scene, b).copy()
        scene.step(scene.arm.goal, False)
        assert scene.suction.held is None
        for _ in range(24):
            scene.step(scene.arm.goal, False)
        drive(scene, tool(scene) + [0, 0, 0.08], False)
        landed = block_position(scene, b)
        assert landed[2] == pytest.approx(H / 2, abs=5e-4)
        np.testing.assert_allclose(landed[:2], held_at[:2], atol=3e-3)
        assert tool(scene)[2] - landed[2] > 0.08
    finally:
        scene.close()


def test_side_contact_does_not_seal():
    # The feeder block with its long axis along y: push into its side face with the cup, vacuum on.
    scene, rng = new_scene(feeder=FeederConfig(position=(-0.2, 0.2), yaw=math.pi / 2, jitter_xy=0.0, jitter_yaw=0.0))
    try:
        b = scene.present_block(rng)
        drive(scene, np.array([-0.24, 0.2, 0.04]), False)
        drive(scene, np.array([-0.24, 0.2, 0.003]), True)
        drive(scene, np.array([-0.19, 0.2, 0.003]), True, max_steps=40)
        contacts = p.getContactPoints(bodyA=scene.arm.body, bodyB=scene.blocks.bodies[b],
                                      physicsClientId=scene.world.client)
        moved = block_position(scene, b)[0] - (-0.2)
        assert contacts or moved > 0.005  # the cup did push the block
        assert scene.suction.held is None
    finally:
        scene.close()


def ramp_scene(tilt_deg: float):
    """A block resting on a static ramp tilted about y, its top face tilt_deg from horizontal."""
    scene, rng = new_scene()
    c = scene.world.client
    quat = p.getQuaternionFromEuler((0.0, math.radians(tilt_deg), 0.0))
    R = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
    centre = np.array([-0.2, 0.18, 0.05])
    shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=(0.06, 0.03, 0.005), physicsClientId=c)
    ramp = p.createMultiBody(0, shape, -1, centre, quat, physicsClientId=c)
    p.changeDynamics(ramp, -1, lateralFriction=2.0, physicsClientId=c)
    block_centre = centre + R @ [0, 0, 0.005 + H / 2 + 1e-5]
    b = scene.blocks.spawn(block_centre, 0.0)
    p.resetBasePositionAndOrientation(scene.blocks.bodies[b], block_centre, quat, physicsClientId=c)
    for _ in range(100):
        scene.world.step()
    return scene, b, R


@pytest.mark.parametrize("tilt_deg, seals", [(15.0, True), (35.0, False)])
def test_suction_seals_only_on_a_near_horizontal_face(tilt_deg, seals):
    scene, b, R = ramp_scene(tilt_deg)
    try:
        resting = block_position(scene, b).copy()
        face = resting + R @ [0, 0, H / 2]
        drive(scene, face + [0, 0, 0.04], False)
        drive(scene, face + [0, 0, -0.004], True, max_steps=60, stop_when_held=True)
        contacts = p.getContactPoints(bodyA=scene.arm.body, linkIndexA=5, bodyB=scene.blocks.bodies[b],
                                      physicsClientId=scene.world.client)
        if seals:
            assert scene.suction.held == b
        else:
            assert contacts, "the cup must touch the tilted face for this test to mean anything"
            assert scene.suction.held is None
            normal_z = max(c[7][2] for c in contacts)
            assert normal_z < math.cos(math.radians(25))  # the default max_tilt
    finally:
        scene.close()


# --------------------------------------------------------------------------- the arm: no teleporting


def test_arm_respects_velocity_limits_on_a_big_jump():
    scene, _ = new_scene()
    v_max = np.array(SPEC.velocity_limits)
    try:
        goal = np.radians([80.0, 100.0, -20.0, -130.0, 80.0])
        scene.arm.set_goal(goal)
        n, dt = scene.physics.substeps, scene.physics.time_step
        q_prev = scene.arm.joint_state()[0]
        peak, peak_avg = np.zeros(5), np.zeros(5)
        tool_prev = tool(scene)
        tool_peak = 0.0
        for _ in range(90):
            for setpoint in scene.arm.plan_substeps(n, dt):
                scene.arm.command(setpoint)
                scene.world.step()
                q, qd = scene.arm.joint_state()
                peak = np.maximum(peak, np.abs(qd))
            peak_avg = np.maximum(peak_avg, np.abs(q - q_prev) / (n * dt))
            tool_peak = max(tool_peak, float(np.linalg.norm(tool(scene) - tool_prev)) / (n * dt))
            q_prev, tool_prev = q, tool(scene)
        assert np.all(peak <= 1.1 * v_max), peak / v_max
        assert np.all(peak_avg <= 1.1 * v_max), peak_avg / v_max
        assert peak.max() > 0.5 * v_max.max()  # it did move fast, within the limits
        np.testing.assert_allclose(q, goal, atol=math.radians(0.5))  # and got there
        assert tool_peak < 2.5  # m/s
    finally:
        scene.close()


def test_scene_step_does_not_teleport():
    scene, _ = new_scene()
    v_max = np.array(SPEC.velocity_limits)
    try:
        far = inverse_kinematics((0.2, 0.15, 0.05), None)
        q_prev = scene.arm.joint_state()[0]
        for _ in range(40):
            scene.step(far, False)
            q, qd = scene.arm.joint_state()
            assert np.all(np.abs(q - q_prev) <= 1.1 * v_max * scene.physics.control_dt)
            assert np.all(np.abs(qd) <= 1.1 * v_max)
            q_prev = q
    finally:
        scene.close()


def test_setpoint_moves_smoothly():
    scene, _ = new_scene()
    arm = scene.arm
    v_max = np.array(SPEC.velocity_limits)
    try:
        n, dt = 20, 1 / 480
        T = n * dt
        start = arm.setpoint.copy()
        goal = np.radians([-85.0, 110.0, -120.0, -30.0, -85.0])
        arm.set_goal(goal)
        previous, v_prev = start, np.zeros(5)
        for _ in range(120):
            steps = np.asarray(arm.plan_substeps(n, dt))
            assert steps.shape == (n, 5)
            increments = np.diff(np.vstack([previous, steps]), axis=0)
            assert np.all(np.abs(increments) <= v_max * dt * (1 + 1e-9))  # speed limit
            v = increments[-1] / dt
            assert np.all(np.abs(increments - increments[0]) < 1e-12)  # constant speed within a control step
            assert np.max(np.abs(v - v_prev)) <= arm.max_acceleration * T * (1 + 1e-9)  # acceleration limit
            np.testing.assert_allclose(arm.setpoint_velocity, v, atol=1e-9)
            # No overshoot: every joint stays between its start and the goal.
            lo, hi = np.minimum(start, goal), np.maximum(start, goal)
            assert np.all(steps >= lo - 1e-9) and np.all(steps <= hi + 1e-9)
            previous, v_prev = steps[-1], v
        np.testing.assert_allclose(arm.setpoint, goal, atol=1e-9)
        np.testing.assert_allclose(arm.setpoint_velocity, 0.0, atol=1e-9)
        # All joints move together: the setpoint stays on the line from start to goal.
        direction = (goal - start) / np.linalg.norm(goal - start)
        arm.reset(start)
        arm.set_goal(goal)
        for _ in range(10):
            s = np.asarray(arm.plan_substeps(n, dt))[-1] - start
            assert np.linalg.norm(s - np.dot(s, direction) * direction) < 1e-9
    finally:
        scene.close()


def test_goal_is_clipped_to_joint_limits():
    scene, _ = new_scene()
    try:
        scene.arm.set_goal(np.array([5.0, -5.0, 5.0, -5.0, 5.0]))
        corner = [SPEC.q_max[0], SPEC.q_min[1], SPEC.q_max[2], SPEC.q_min[3], SPEC.q_max[4]]
        np.testing.assert_allclose(scene.arm.goal, corner)
    finally:
        scene.close()


# --------------------------------------------------------------------------- freezing honesty


def tower_layers_frozen(scene, built: int) -> set[int]:
    """Indices of the pre-built tower's blocks more than dynamic_layers layers below its top layer."""
    top_layer = built // 3 - 1
    keep = scene.physics.dynamic_layers
    return {i for i in range(built) if i // 3 <= top_layer - keep}


def test_fast_preset_freezes_the_lower_tower_at_reset():
    scene, rng = new_scene(built=30)
    try:
        assert {int(i) for i in scene.blocks.frozen} == tower_layers_frozen(scene, 30)  # layers 0..7 of 10
        b = scene.present_block(rng)
        for i in range(len(scene.blocks)):
            expected = 0.0 if i in scene.blocks.frozen else BLOCK_MASS
            assert body_mass(scene, i) == pytest.approx(expected), i
        assert b not in scene.blocks.frozen
        # Frozen blocks really are out of the solver: they do not move at all.
        before = scene.blocks.poses()[0]
        for _ in range(10):
            scene.step(HOME, False)
        after = scene.blocks.poses()[0]
        frozen = sorted(scene.blocks.frozen)
        np.testing.assert_array_equal(after[frozen], before[frozen])
    finally:
        scene.close()


def test_full_preset_never_freezes():
    scene, rng = new_scene(built=15, physics=PhysicsConfig.preset("full"))
    try:
        b = scene.present_block(rng)
        assert scene.blocks.frozen == set()
        pick(scene, b)
        drive(scene, block_position(scene, b) + [0, 0, 0.05], True)
        scene.step(scene.arm.goal, False)  # release
        for _ in range(30):
            scene.step(scene.arm.goal, False)
            assert scene.blocks.frozen == set()
        assert all(body_mass(scene, i) == pytest.approx(BLOCK_MASS) for i in range(len(scene.blocks)))
    finally:
        scene.close()


def test_after_a_release_every_block_is_dynamic_until_all_rest():
    scene, rng = new_scene(built=24)
    try:
        b = scene.present_block(rng)
        frozen_before = set(scene.blocks.frozen)
        assert frozen_before
        pick(scene, b)
        drive(scene, block_position(scene, b) + [0, 0, 0.02], True)
        assert scene.blocks.frozen == frozen_before  # carrying keeps the lower tower frozen

        # Record every physics step from the release on.
        log = []  # (number of frozen blocks, fastest block speed) after each physics step
        world_step = scene.world.step

        def logged_step():
            world_step()
            v, w = scene.blocks.velocities()
            log.append((len(scene.blocks.frozen), float(np.linalg.norm(v, axis=1).max())))

        scene.world.step = logged_step
        scene.step(scene.arm.goal, False)  # the release: the block drops ~5 mm
        assert scene.suction.held is None
        steps = 0
        while scene.settling and steps < 100:
            scene.step(scene.arm.goal, False)
            steps += 1
        scene.world.step = world_step

        assert not scene.settling, "the scene never came to rest"
        assert max(speed for _, speed in log) > 0.05  # the block did fall
        # While anything moved, nothing was frozen.
        for n_frozen, speed in log:
            if speed >= scene.rest_speed:
                assert n_frozen == 0
        assert all(n == 0 for n, _ in log), "a block was frozen during the physics steps after a release"
        # Once all rest, the lower tower is frozen again.
        assert scene.all_at_rest()
        assert {int(i) for i in scene.blocks.frozen} >= tower_layers_frozen(scene, 24)
        assert all(body_mass(scene, i) == 0.0 for i in scene.blocks.frozen)
    finally:
        scene.close()


def test_unfreeze_all_restores_mass_and_inertia():
    scene, _ = new_scene(built=15)
    try:
        frozen = sorted(scene.blocks.frozen)
        assert frozen and all(body_mass(scene, i) == 0.0 for i in frozen)
        scene.blocks.unfreeze_all()
        assert scene.blocks.frozen == set()
        c = scene.world.client
        for i in frozen:
            info = p.getDynamicsInfo(scene.blocks.bodies[i], -1, physicsClientId=c)
            assert info[0] == pytest.approx(BLOCK_MASS)
            np.testing.assert_allclose(info[2], LAYOUT.block.inertia, rtol=1e-6)
    finally:
        scene.close()


def test_a_release_wakes_every_block_once(monkeypatch):
    """The release wakes the tower: each block, frozen or not, gets one wake-up call."""
    scene, _ = new_scene(built=15)
    try:
        block = scene.present_block_in_cup(inverse_kinematics((0.0, 0.2, 0.2), None), 0.3)
        assert scene.blocks.frozen and scene.suction.held == block
        wakes = []
        change_dynamics = p.changeDynamics

        def counting(body, link, **kwargs):
            if kwargs.get("activationState") == p.ACTIVATION_STATE_WAKE_UP:
                wakes.append(body)
            return change_dynamics(body, link, **kwargs)

        monkeypatch.setattr(p, "changeDynamics", counting)
        scene.step(scene.arm.goal, False)
        assert scene.suction.held is None and scene.blocks.frozen == set()
        assert sorted(wakes) == sorted(scene.blocks.bodies)
    finally:
        scene.close()


def test_loose_block_next_to_the_tower_is_not_frozen():
    scene, rng = new_scene(built=12)  # 4 layers
    try:
        b = scene.present_block(rng)
        pick(scene, b)
        cx, cy = LAYOUT.center
        beside = np.array([cx - 0.06, cy, 0.0])  # on the table 10 mm clear of the tower, 60 mm from its centre
        drive(scene, block_position(scene, b) + [0, 0, 0.12], True)
        drive(scene, beside + [0, 0, 0.12], True)
        drive(scene, beside + [0, 0, H + 0.0015], True, max_steps=60)
        scene.step(scene.arm.goal, False)  # release 1.5 mm above the table
        for _ in range(60):
            if not scene.settling:
                break
            scene.step(scene.arm.goal, False)
        assert not scene.settling
        assert block_position(scene, b)[2] == pytest.approx(H / 2, abs=1e-3)
        assert b not in scene.blocks.frozen
        assert body_mass(scene, b) == pytest.approx(BLOCK_MASS)
    finally:
        scene.close()


# --------------------------------------------------------------------------- a pre-built tower stands


def test_tall_tower_stands_at_reset_with_every_block_dynamic():
    env = JengaTowerEnv(start_layers=17)
    try:
        env.reset(seed=0)
        scene = env.scene
        tower = list(range(51))
        before = scene.blocks.poses()[0][tower]
        scene.stand(1.0)  # every block dynamic, the arm still
        assert scene.blocks.frozen == set()
        after = scene.blocks.poses()[0][tower]
        drift = np.linalg.norm(after - before, axis=1).max()
        assert drift < 0.001, drift
        assert scene.world.sim_time == pytest.approx(1.0, abs=0.01)
    finally:
        env.close()


def test_tall_tower_stands_with_zero_action_full_preset():
    env = JengaTowerEnv(start_layers=17, physics="full")
    try:
        env.reset(seed=1)
        tower = list(range(51))
        before = env.scene.blocks.poses()[0][tower]
        action = np.array([0, 0, 0, 0, -1], dtype=np.float32)
        for _ in range(24):  # 1 s
            obs, reward, terminated, truncated, info = env.step(action)
            assert not terminated and not info["collapsed"]
        assert env.scene.blocks.frozen == set()
        after = env.scene.blocks.poses()[0][tower]
        assert np.linalg.norm(after - before, axis=1).max() < 0.001
        assert info["tower_drift"] < 0.0015  # from the nominal slots, with the 0.3 mm build noise
        assert info["disturbance"] < 0.001
    finally:
        env.close()


@pytest.mark.parametrize("preset, free_air", [("fast", 10), ("full", 50)])
def test_solver_iterations_drop_only_while_the_held_block_is_clear(preset, free_air):
    scene, rng = new_scene(physics=PhysicsConfig.preset(preset))
    full = scene.physics.solver_iterations
    try:
        b = scene.present_block(rng)
        assert scene.world._solver_iterations == full
        pick(scene, b)
        top = block_position(scene, b) + [0, 0, H / 2]
        drive(scene, top + [0, 0, 0.004], True)  # lifted 4 mm: the table is within the margin
        assert scene.world._solver_iterations == full
        drive(scene, top + [0, 0, 0.10], True)  # 10 cm up: nothing within 2 cm
        scene.step(scene.arm.goal, True)
        assert scene.suction.held == b
        assert scene.world._solver_iterations == free_air
        scene.step(scene.arm.goal, False)  # released: back to the full count
        assert scene.world._solver_iterations == full
    finally:
        scene.close()
