"""The Jenga blocks in PyBullet: spawning, reading their state, freezing the settled ones."""

from __future__ import annotations

import numpy as np
import pybullet as p

from jenga_gym.sim.world import World
from jenga_gym.tower import BlockSpec
from jenga_gym.urdf import block_urdf, urdf_file

__all__ = ["Blocks"]

_DEFAULT_GROUP, _FROZEN_GROUP, _ALL = 1, 2, 0xFFFF


class Blocks:
    """Every block in the world, indexed in the order they were spawned.

    :param world: the PyBullet world
    :param block: the block's size and mass
    """

    def __init__(self, world: World, block: BlockSpec | None = None):
        self.world = world
        self.spec = block or BlockSpec()
        self._urdf = str(urdf_file(block_urdf(self.spec)))
        self.bodies: list[int] = []
        self.frozen: set[int] = set()

    def clear(self) -> None:
        """Forget the blocks of a world that has been reset."""
        self.bodies = []
        self.frozen = set()

    def __len__(self) -> int:
        return len(self.bodies)

    def spawn(self, position, yaw: float) -> int:
        """Add a block lying flat with its centre at ``position`` (m) and its long axis at ``yaw`` (rad).

        :return: the block's index
        """
        c = self.world.client
        cfg = self.world.physics
        # Maximal coordinates: a plain rigid body, cheaper than a one-link multibody, and it can sleep.
        body = p.loadURDF(self._urdf, position, p.getQuaternionFromEuler((0, 0, yaw)),
                          useMaximalCoordinates=True, physicsClientId=c)
        p.changeDynamics(
            body, -1, lateralFriction=cfg.block_friction, spinningFriction=0.0, rollingFriction=0.0,
            restitution=0.0, frictionAnchor=1, linearDamping=0.0, angularDamping=0.0,
            activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING if cfg.sleeping else p.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=c,
        )
        self.bodies.append(body)
        return len(self.bodies) - 1

    def poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Centre positions (n, 3) (m) and quaternions (n, 4) (x, y, z, w) of every block."""
        c = self.world.client
        states = [p.getBasePositionAndOrientation(b, physicsClientId=c) for b in self.bodies]
        if not states:
            return np.zeros((0, 3)), np.zeros((0, 4))
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def velocities(self, indices=None) -> tuple[np.ndarray, np.ndarray]:
        """Linear (m/s) and angular (rad/s) velocities, shape (k, 3) each."""
        c = self.world.client
        idx = range(len(self.bodies)) if indices is None else indices
        states = [p.getBaseVelocity(self.bodies[i], physicsClientId=c) for i in idx]
        if not states:
            return np.zeros((0, 3)), np.zeros((0, 3))
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def freeze(self, indices) -> None:
        """Take blocks out of the solver: static and asleep, where they stand."""
        c = self.world.client
        for i in indices:
            if i not in self.frozen:
                p.changeDynamics(self.bodies[i], -1, mass=0.0, physicsClientId=c)
                # Asleep, a static body also skips the per-step bounding-box update; in its own
                # collision group it makes no contacts with the other frozen blocks (their
                # hundreds of contact points would still cost solver set-up time).
                p.changeDynamics(self.bodies[i], -1, activationState=p.ACTIVATION_STATE_SLEEP, physicsClientId=c)
                p.setCollisionFilterGroupMask(self.bodies[i], -1, _FROZEN_GROUP, _ALL & ~_FROZEN_GROUP,
                                              physicsClientId=c)
                self.frozen.add(i)

    def unfreeze_all(self) -> None:
        """Every block dynamic and awake again, with its true mass and inertia."""
        c = self.world.client
        mass, inertia = self.spec.mass, self.spec.inertia
        for i in sorted(self.frozen):
            p.setCollisionFilterGroupMask(self.bodies[i], -1, _DEFAULT_GROUP, _ALL, physicsClientId=c)
            p.changeDynamics(self.bodies[i], -1, mass=mass, localInertiaDiagonal=inertia,
                             activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=c)
        self.frozen = set()
