"""The suction cup: a force-limited fixed constraint, made only when the cup touches a block's
top face, removed on command. A held block can still be torn off, slip or hit things."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from jenga_gym.sim.arm import TOOL_LINK_INDEX, Arm
from jenga_gym.sim.blocks import Blocks

__all__ = ["Suction"]
SUCTION_ERP = 0.8


class Suction:
    """Vacuum gripper on the tool link.

    :param arm: the arm carrying the cup
    :param blocks: what it can pick
    :param max_force: holding force of the vacuum (N); a held block weighs about 0.17 N
    :param max_tilt: largest angle between the contact normal and the vertical that still seals (rad)
    :param release_steps: control steps the vacuum takes to vent: a held block is let go once the command
        has been off this many steps in a row (1: at the first)
    """

    def __init__(self, arm: Arm, blocks: Blocks, max_force: float = 10.0, max_tilt: float = math.radians(25),
                 release_steps: int = 1):
        self.arm = arm
        self.blocks = blocks
        self.max_force = max_force
        self._min_normal_z = math.cos(max_tilt)
        self.release_steps = int(release_steps)
        self._off_steps = 0  # control steps the command has been off, in a row
        self.on = False
        self.held: int | None = None
        self._constraint = -1
        self.cup_collides = True  # whether the cup collides with the held block (see set_cup_collision)

    def reset(self) -> None:
        """Vacuum off, nothing held; a constraint still in the world is removed (a kept world)."""
        if self._constraint >= 0 and self.arm.world.connected:
            self.set_cup_collision(True)
            p.removeConstraint(self._constraint, physicsClientId=self.arm.world.client)
        self.on = False
        self.held = None
        self._constraint = -1
        self._off_steps = 0
        self.cup_collides = True

    def set(self, on: bool) -> bool:
        """The vacuum's command for one control step. :return: True when this released a held block
        (the command off for ``release_steps`` steps in a row)."""
        self.on = bool(on)
        self._off_steps = 0 if self.on else self._off_steps + 1
        if self._off_steps >= self.release_steps and self.held is not None:
            self.set_cup_collision(True)
            p.removeConstraint(self._constraint, physicsClientId=self.arm.world.client)
            self.held, self._constraint = None, -1
            return True
        return False

    def set_cup_collision(self, enabled: bool) -> None:
        """Let the cup collide with the held block or not (a pair filter: no body is re-added, so
        the world's object order is untouched). Without a held block the contact is always on."""
        enabled = bool(enabled) or self.held is None
        if enabled != self.cup_collides:
            p.setCollisionFilterPair(self.arm.body, self.blocks.bodies[self.held], TOOL_LINK_INDEX, -1,
                                     int(enabled), physicsClientId=self.arm.world.client)
            self.cup_collides = enabled

    def touched_block(self) -> int | None:
        """The block whose top face the cup touches, if the vacuum is on and holds nothing."""
        if not self.on or self.held is not None:
            return None
        c = self.arm.world.client
        contacts = p.getContactPoints(bodyA=self.arm.body, linkIndexA=TOOL_LINK_INDEX, physicsClientId=c)
        if not contacts:
            return None
        body_to_index = {b: i for i, b in enumerate(self.blocks.bodies)}
        for contact in contacts:
            index = body_to_index.get(contact[2])
            # normalOnB points from the block to the cup: upward for a cup on a top face.
            # A contact point may still be apart (Bullet reports them up to about a millimetre
            # before touching): the cup seals only once it touches (distance <= 0).
            if index is not None and contact[7][2] >= self._min_normal_z and contact[8] <= 0.0:
                return index
        return None

    def attach(self, index: int) -> None:
        """Seal onto block ``index`` where it is relative to the cup (it must be dynamic).

        The constraint's parent frame is given relative to the tool link's centre of mass, which
        is how PyBullet reads ``parentFramePosition`` (bullet3 issue #3205), not relative to the
        link frame {E}. (Bug fix, in every preset: the link frame, 5 mm below the link's centre of
        mass, put the constraint's target 5 mm inside the cup, so the constraint pulled at its
        force limit the whole time against the cup's contacts and the block wobbled by up to
        0.1 mm and 0.9 deg in the cup.) With the pull gone, the seal waits for the cup to touch
        (see :meth:`touched_block`): a seal from a contact point still apart would leave the block
        hanging below the cup by that gap.
        """
        if index in self.blocks.frozen:
            raise RuntimeError(f"block {index} is frozen (static): unfreeze it before attaching")
        c = self.arm.world.client
        body = self.blocks.bodies[index]
        com_pos, com_quat = self.arm.tool_com_pose()
        block_pos, block_quat = p.getBasePositionAndOrientation(body, physicsClientId=c)
        # Hold the block where it is relative to the cup: a sloppy pick stays sloppy.
        inv_pos, inv_quat = p.invertTransform(com_pos, com_quat)
        rel_pos, rel_quat = p.multiplyTransforms(inv_pos, inv_quat, block_pos, block_quat)
        self._constraint = p.createConstraint(
            self.arm.body, TOOL_LINK_INDEX, body, -1, p.JOINT_FIXED, (0, 0, 0),
            parentFramePosition=rel_pos, childFramePosition=(0, 0, 0),
            parentFrameOrientation=rel_quat, childFrameOrientation=(0, 0, 0, 1), physicsClientId=c,
        )
        p.changeConstraint(self._constraint, maxForce=self.max_force, erp=SUCTION_ERP, physicsClientId=c)
        # A block put to sleep must move with the cup from the first step.
        p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=c)
        self.held = index
        self.cup_collides = True

    def constraint_force(self) -> np.ndarray | None:
        """The suction constraint's force on the held block (N, world axes), or None if nothing is held."""
        if self._constraint < 0:
            return None
        return np.array(p.getConstraintState(self._constraint, physicsClientId=self.arm.world.client)[:3])
