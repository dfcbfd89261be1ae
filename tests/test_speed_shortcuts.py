"""Tests of the speed work's shortcuts and fixes: the suction frame, the cup contact in free air,
the explicit sleep of resting blocks, the kept world at reset, and the settings that switch them."""

from __future__ import annotations

import hashlib

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest

import jenga_gym  # noqa: F401  (registers JengaTower-v0)
from agents.scripted import ScriptedExpert
from jenga_gym.envs.jenga_tower import HOME_TOOL
from jenga_gym.kinematics import ArmSpec, forward_kinematics, frame_yaw, inverse_kinematics
from jenga_gym.sim import JengaScene, PhysicsConfig
from jenga_gym.sim.arm import TOOL_LINK_INDEX
from jenga_gym.success import block_yaw
from jenga_gym.tower import TowerLayout

HOME = inverse_kinematics(HOME_TOOL, None)
H = TowerLayout().block.height


def _drive(scene, target, suction, steps=150, stop_when_held=False):
    q = inverse_kinematics(tuple(float(v) for v in target), None)
    for _ in range(steps):
        scene.step(q, suction)
        if stop_when_held and scene.suction.held is not None:
            return
        if (np.linalg.norm(scene.arm.tool_pose()[0] - target) < 5e-4
                and np.abs(scene.arm.joint_state()[1]).max() < 0.01):
            return


def _picked_scene(physics: PhysicsConfig, built: int = 0):
    scene = JengaScene(physics=physics)
    rng = np.random.default_rng(0)
    scene.reset(rng, built, HOME)
    b = scene.present_block(rng)
    top = scene.blocks.poses()[0][b] + [0, 0, H / 2]
    _drive(scene, top + [0, 0, 0.04], False)
    _drive(scene, top + [0, 0, -0.004], True, steps=60, stop_when_held=True)
    assert scene.suction.held == b
    return scene, b, top


def _block_in_cup(scene, b):
    """The held block's pose in the tool link's frame: position (m), quaternion."""
    c = scene.world.client
    tool_pos, tool_quat = scene.arm.tool_pose()
    pos, quat = p.getBasePositionAndOrientation(scene.blocks.bodies[b], physicsClientId=c)
    inv = p.invertTransform(tool_pos, tool_quat)
    return p.multiplyTransforms(*inv, pos, quat)


# --------------------------------------------------------------------------- settings


def test_new_physics_flags_default_and_presets():
    fast, full, precise = (PhysicsConfig.preset(n) for n in ("fast", "full", "precise"))
    assert not fast.free_air_cup_collision and fast.sleep_resting_blocks and fast.keep_world
    for cfg in (full, precise):  # no shortcut: the cup always collides, nothing is put to sleep
        assert cfg.free_air_cup_collision and not cfg.sleep_resting_blocks
        assert cfg.dynamic_layers is None and cfg.free_air_iterations is None


@pytest.mark.parametrize("name", ["free_air_cup_collision", "sleep_resting_blocks", "keep_world", "sleeping",
                                  "release_wakes_tower"])
@pytest.mark.parametrize("value", [1, 0, "yes", None])
def test_new_physics_flags_must_be_bools(name, value):
    with pytest.raises(ValueError, match=name):
        PhysicsConfig(**{name: value})


def test_sleep_resting_blocks_needs_sleeping():
    with pytest.raises(ValueError, match="sleep_resting_blocks"):
        PhysicsConfig(sleeping=False)
    assert not PhysicsConfig(sleeping=False, sleep_resting_blocks=False).sleeping


# --------------------------------------------------------------------------- suction


@pytest.mark.parametrize("preset", ["fast", "full"])
def test_held_block_keeps_its_pose_in_the_cup_during_a_free_air_carry(preset):
    scene, b, top = _picked_scene(PhysicsConfig.preset(preset))
    try:
        _drive(scene, top + [0, 0, 0.08], True)  # lift clear of everything
        start_pos, start_quat = _block_in_cup(scene, b)
        forces = []
        for target in (top + [0.06, 0.03, 0.10], top + [-0.04, 0.05, 0.08], top + [0.0, 0.0, 0.09]):
            q = inverse_kinematics(tuple(float(v) for v in target), None)
            for _ in range(40):
                scene.step(q, True)
                assert scene.suction.held == b
                assert not scene.world.bodies_near(scene.blocks.bodies[b], 0.02, ignore=(scene.arm.body,))
                pos, quat = _block_in_cup(scene, b)
                assert np.linalg.norm(np.subtract(pos, start_pos)) < 2e-5  # 0.02 mm
                angle = 2 * np.arccos(min(1.0, abs(float(np.dot(quat, start_quat)))))
                assert np.degrees(angle) < 0.1
                forces.append(np.linalg.norm(scene.suction.constraint_force()))
        # Far below the 10 N limit: without the cup's contact ("fast" in free air) the constraint
        # carries just the weight and the inertial load; with it ("full") it also holds the block
        # against the cup face.
        weight = scene.layout.block.mass * scene.physics.gravity
        if preset == "fast":
            assert np.median(forces) < 2 * weight
        assert max(forces) < 0.4 * scene.suction.max_force
    finally:
        scene.close()


def test_cup_contact_is_off_only_in_free_air():
    scene, b, top = _picked_scene(PhysicsConfig())
    try:
        c = scene.world.client
        assert scene.suction.cup_collides  # at the seal, pressing on the table
        _drive(scene, top + [0, 0, 0.08], True)
        scene.step(scene.arm.goal, True)
        assert not scene.suction.cup_collides
        _drive(scene, top + [0, 0, 0.005], True)  # near the table again
        assert scene.suction.cup_collides
        _drive(scene, top + [0, 0, 0.08], True)
        scene.step(scene.arm.goal, True)
        assert not scene.suction.cup_collides
        scene.step(scene.arm.goal, False)  # a release restores the contact
        assert scene.suction.cup_collides and scene.suction.held is None
        # ... and the cup touches the block again when it comes down on it.
        for _ in range(30):  # the block drops to the table
            scene.step(scene.arm.goal, False)
        landed = scene.blocks.poses()[0][b] + [0, 0, H / 2]
        _drive(scene, landed + [0, 0, 0.03], False)
        _drive(scene, landed + [0, 0, -0.002], False, steps=60)
        assert p.getContactPoints(scene.arm.body, scene.blocks.bodies[b], TOOL_LINK_INDEX, -1, physicsClientId=c)
    finally:
        scene.close()


def test_full_preset_keeps_the_cup_contact():
    scene, b, top = _picked_scene(PhysicsConfig.preset("full"))
    try:
        _drive(scene, top + [0, 0, 0.08], True)
        scene.step(scene.arm.goal, True)
        assert scene.suction.held == b and scene.suction.cup_collides
    finally:
        scene.close()


# --------------------------------------------------------------------------- sleep


def test_explicit_sleep_after_reset_and_every_block_woken_for_the_stand():
    scene = JengaScene(physics=PhysicsConfig())
    try:
        scene.reset(np.random.default_rng(0), 30, HOME)
        dynamic = [i for i in range(30) if i not in scene.blocks.frozen]
        assert dynamic  # the top layers
        before = scene.blocks.poses()[0]
        for _ in range(50):  # asleep: not even the sub-micrometre settling creep
            scene.world.step()
        assert np.array_equal(scene.blocks.poses()[0][dynamic], before[dynamic])
        woken = []
        original = scene.blocks.wake

        def spy(indices=None):
            woken.append(indices)
            original(indices)

        scene.blocks.wake = spy
        scene.stand(0.05)
        assert woken == [None]  # every block
        assert not scene.blocks.frozen
    finally:
        scene.close()


def test_without_explicit_sleep_the_top_layers_stay_awake_after_reset():
    scene = JengaScene(physics=PhysicsConfig(sleep_resting_blocks=False))
    try:
        scene.reset(np.random.default_rng(0), 30, HOME)
        dynamic = [i for i in range(30) if i not in scene.blocks.frozen]
        before = scene.blocks.poses()[0]
        for _ in range(50):
            scene.world.step()
        assert not np.array_equal(scene.blocks.poses()[0][dynamic], before[dynamic])
    finally:
        scene.close()


def test_a_sleeping_block_is_picked_and_carried():
    scene, b, top = _picked_scene(PhysicsConfig())
    try:  # release it, put it to sleep, and pick it again
        scene.step(scene.arm.goal, False)
        for _ in range(30):
            scene.step(scene.arm.goal, False)
        scene.blocks.sleep([b])
        _drive(scene, top + [0, 0, -0.004], True, steps=60, stop_when_held=True)
        assert scene.suction.held == b
        _drive(scene, top + [0, 0, 0.05], True)
        assert scene.blocks.poses()[0][b][2] > H / 2 + 0.04
    finally:
        scene.close()


# --------------------------------------------------------------------------- reset


def _episode_digest(env, seed, expert, steps=250):
    obs, _ = env.reset(seed=seed)
    digest = hashlib.sha256(obs["observation"].tobytes())
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(expert.predict(obs)[0])
        digest.update(obs["observation"].tobytes() + np.float64(reward).tobytes())
        if terminated or truncated:
            break
    return digest.hexdigest()


def test_same_seed_same_episode_whatever_ran_before():
    expert = ScriptedExpert("cartesian")
    kwargs = dict(start_layers="random", start_held=0.3)
    a = gym.make("JengaTower-v0", **kwargs)
    b = gym.make("JengaTower-v0", **kwargs)
    fresh = gym.make("JengaTower-v0", **kwargs, physics={"keep_world": False})
    try:
        first = {s: _episode_digest(a, s, expert) for s in (4, 1, 7)}
        second = {s: _episode_digest(b, s, expert) for s in (7, 4, 1)}
        assert first == second
        assert len(set(first.values())) == 3
        # A world made fresh at every reset: deterministic too, after other episodes.
        once = _episode_digest(fresh, 1, expert)
        _episode_digest(fresh, 4, expert)
        assert _episode_digest(fresh, 1, expert) == once
    finally:
        for env in (a, b, fresh):
            env.close()


@pytest.mark.parametrize("keep_world", [True, False])
def test_reset_while_a_block_is_held(keep_world):
    env = gym.make("JengaTower-v0", physics={"keep_world": keep_world})
    try:
        env.reset(seed=0, options={"start_held": True})
        env.step(np.r_[np.zeros(4), 1.0])
        assert env.unwrapped.scene.suction.held is not None
        obs, _ = env.reset(seed=0, options={"start_held": False})
        scene = env.unwrapped.scene
        assert scene.suction.held is None and not scene.suction.on
        assert p.getNumConstraints(physicsClientId=scene.world.client) == 0
    finally:
        env.close()


def _world_state(scene):
    c = scene.world.client
    bodies = [scene.arm.body, *scene.blocks.bodies]
    state = []
    for body in bodies:
        state.append(p.getBasePositionAndOrientation(body, physicsClientId=c))
        state.append(p.getBaseVelocity(body, physicsClientId=c))
    state.append([s[:2] for s in p.getJointStates(scene.arm.body, range(5), physicsClientId=c)])
    return state, p.getNumBodies(physicsClientId=c), p.getNumConstraints(physicsClientId=c)


def test_kept_world_after_a_stand_and_a_held_block_equals_a_fresh_one():
    used = JengaScene(physics=PhysicsConfig())
    fresh = JengaScene(physics=PhysicsConfig())
    try:
        used.reset(np.random.default_rng(3), 12, HOME)
        block = used.present_block_in_cup(inverse_kinematics((0.0, 0.2, 0.2), None), 0.3)
        used.step(used.arm.goal, True)
        assert used.suction.held == block
        used.stand(0.5)
        used.reset(np.random.default_rng(9), 21, HOME)
        fresh.reset(np.random.default_rng(9), 21, HOME)
        assert _world_state(used) == _world_state(fresh)
        assert used.suction.held is None and not used.suction.on and used.suction.cup_collides
        for _ in range(5):
            used.step(HOME, False)
            fresh.step(HOME, False)
        assert _world_state(used) == _world_state(fresh)
    finally:
        used.close()
        fresh.close()


# --------------------------------------------------------------------------- faster, identical helpers


def test_single_configuration_forward_kinematics_equals_the_batched_path_to_the_last_bit():
    spec = ArmSpec()
    qs = np.random.default_rng(0).uniform(spec.q_min, spec.q_max, size=(500, 5))
    batched = forward_kinematics(qs, spec)
    for q, T_batched in zip(qs, batched, strict=True):
        T = forward_kinematics(q, spec)  # the scalar path
        assert np.array_equal(T, T_batched) and np.array_equal(T, forward_kinematics(q[None], spec)[0])
        assert frame_yaw(T) == frame_yaw(T_batched)
    with pytest.raises(ValueError, match="finite"):
        forward_kinematics(np.array([0.0, np.nan, 0.0, 0.0, 0.0]), spec)


def test_single_quaternion_block_yaw_equals_the_batched_path_to_the_last_bit():
    quats = np.random.default_rng(1).normal(size=(500, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    batched = block_yaw(quats)
    assert all(block_yaw(q) == yaw for q, yaw in zip(quats, batched, strict=True))
    assert all(block_yaw(tuple(q)) == yaw for q, yaw in zip(quats[:20], batched[:20], strict=True))


def test_frozen_block_poses_are_the_simulators():
    scene = JengaScene(physics=PhysicsConfig())
    try:
        scene.reset(np.random.default_rng(0), 36, HOME)
        assert scene.blocks.frozen
        c = scene.world.client
        positions, quats = scene.blocks.poses()
        for i, body in enumerate(scene.blocks.bodies):
            pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=c)
            assert tuple(positions[i]) == pos and tuple(quats[i]) == quat
    finally:
        scene.close()


# --------------------------------------------------------------------------- waking the top only


def _released_on_a_tall_tower(physics: PhysicsConfig, before_release=None):
    """A scene with 30 blocks built (layers 0-9), a block carried over the tower and let go 2 mm above
    the first slot of layer 10 (``before_release(scene)`` called just before): the scene after the release
    step, the block, and the blocks frozen before it."""
    scene, b, _ = _picked_scene(physics, built=30)
    slot, _ = TowerLayout().slot_pose(10, 0)
    _drive(scene, slot + [0, 0, 0.06], True)
    _drive(scene, slot + [0, 0, 0.002], True)
    frozen = set(scene.blocks.frozen)
    assert frozen and scene.suction.held == b
    if before_release is not None:
        before_release(scene)
    scene.step(scene.arm.goal, False)  # let go
    return scene, b, frozen


def test_a_release_with_the_flag_off_keeps_the_frozen_layers_frozen_while_nothing_moves_on_them():
    scene, b, frozen = _released_on_a_tall_tower(PhysicsConfig(release_wakes_tower=False))
    try:
        assert frozen <= scene.blocks.frozen  # the release woke only the dynamic layers
        scene._wake_top()  # still settling, say, when the feeder presents the next block: it is no knock
        scene.present_block(np.random.default_rng(1))
        unfrozen = []
        original = scene.blocks.unfreeze_all
        scene.blocks.unfreeze_all = lambda: (unfrozen.append(True), original())
        for _ in range(40):
            scene.step(scene.arm.goal, False)
        assert not unfrozen and frozen <= scene.blocks.frozen and not scene.settling  # settled, none woken
    finally:
        scene.close()
    unfrozen = []

    def spy(scene):
        original = scene.blocks.unfreeze_all
        scene.blocks.unfreeze_all = lambda: (unfrozen.append(len(scene.blocks.frozen)), original())

    scene, _, frozen = _released_on_a_tall_tower(PhysicsConfig(), spy)
    try:
        assert unfrozen == [len(frozen)]  # the default: the release made the whole tower dynamic
    finally:
        scene.close()


def test_motion_on_the_frozen_part_wakes_the_whole_tower():
    knocked = []

    def knock(scene):
        # A block of the lowest dynamic layer (the one resting on the frozen part) knocked at 0.5 m/s: friction
        # stops it within the step, 6 mm on.
        positions, _ = scene.blocks.poses()
        frozen_top = max(positions[i, 2] for i in scene.blocks.frozen)
        resting_on_it = [i for i in range(30)
                         if i not in scene.blocks.frozen and positions[i, 2] < frozen_top + 1.5 * H]
        assert resting_on_it
        knocked.append(resting_on_it[0])
        scene.blocks.wake(resting_on_it[:1])
        p.resetBaseVelocity(scene.blocks.bodies[resting_on_it[0]], [0.5, 0.0, 0.0], [0, 0, 0],
                            physicsClientId=scene.world.client)

    scene, _, _ = _released_on_a_tall_tower(PhysicsConfig(release_wakes_tower=False), knock)
    try:
        assert knocked and not scene.blocks.frozen and scene.settling  # every block dynamic again
    finally:
        scene.close()


def test_an_expert_build_with_the_flag_off_places_what_the_default_places():
    outcomes = []
    for flag in (True, False):
        env = gym.make("JengaTower-v0", blocks_per_episode=9, start_layers=10,
                       physics=PhysicsConfig(release_wakes_tower=flag))
        try:
            expert = ScriptedExpert.for_env(env.unwrapped)
            obs, info = env.reset(seed=5)
            terminated = truncated = False
            while not (terminated or truncated):
                obs, _, terminated, truncated, info = env.step(expert.predict(obs)[0])
            outcomes.append((info["blocks_placed"], info["is_success"], info["collapsed"]))
        finally:
            env.close()
    assert outcomes[0] == outcomes[1] == (9, True, False)
