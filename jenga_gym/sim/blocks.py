"""The Jenga blocks in PyBullet: spawning, reading their state, freezing the settled ones, putting
the resting ones to sleep."""

from __future__ import annotations

import numpy as np
import pybullet as p

from jenga_gym.sim.world import World
from jenga_gym.tower import BlockSpec

__all__ = ["Blocks"]

_DEFAULT_GROUP, _FROZEN_GROUP, _ALL = 1, 2, 0xFFFF
BLOCK_RGBA = (0.87, 0.72, 0.50, 1.0)  # wood, as the block's URDF has it


class Blocks:
    """Every block in the world, indexed in the order they were spawned.

    :param world: the PyBullet world
    :param block: the block's size and mass
    """

    def __init__(self, world: World, block: BlockSpec | None = None):
        self.world = world
        self.spec = block or BlockSpec()
        self.bodies: list[int] = []
        self.frozen: set[int] = set()
        self._frozen_pose: dict[int, tuple] = {}  # a frozen (static) block cannot move: its pose, read once
        self._shapes: tuple[int, int] | None = None  # (collision, visual) shape of the world, made once

    def clear(self) -> None:
        """Forget the blocks of a world that has been reset (its shapes went with it)."""
        self.bodies = []
        self.frozen = set()
        self._frozen_pose = {}
        self._shapes = None

    def remove_all(self) -> None:
        """Take every block out of a world that is kept: last made first, so the world's object
        arrays (and with them the solver's order) end as they were before the first block."""
        c = self.world.client
        for body in reversed(self.bodies):
            p.removeBody(body, physicsClientId=c)
        self.bodies = []
        self.frozen = set()
        self._frozen_pose = {}

    def __len__(self) -> int:
        return len(self.bodies)

    def _shape(self) -> tuple[int, int]:
        if self._shapes is None:
            c = self.world.client
            half = [0.5 * v for v in self.spec.size]
            self._shapes = (p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c),
                            p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=BLOCK_RGBA,
                                                physicsClientId=c))
        return self._shapes

    def _set_up(self, body: int) -> None:
        cfg = self.world.physics
        p.changeDynamics(
            body, -1, lateralFriction=cfg.block_friction, spinningFriction=0.0, rollingFriction=0.0,
            restitution=0.0, frictionAnchor=1, linearDamping=0.0, angularDamping=0.0,
            activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING if cfg.sleeping else p.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=self.world.client,
        )

    def spawn(self, position, yaw: float) -> int:
        """Add a block lying flat with its centre at ``position`` (m) and its long axis at ``yaw`` (rad).

        :return: the block's index
        """
        collision, visual = self._shape()
        # Maximal coordinates: a plain rigid body, cheaper than a one-link multibody, and it can sleep.
        # Its inertia is the box's, from the collision shape and the mass (BlockSpec.inertia).
        body = p.createMultiBody(self.spec.mass, collision, visual, basePosition=[float(v) for v in position],
                                 baseOrientation=p.getQuaternionFromEuler((0, 0, float(yaw))),
                                 useMaximalCoordinates=True, physicsClientId=self.world.client)
        self._set_up(body)
        self.bodies.append(body)
        return len(self.bodies) - 1

    def spawn_many(self, positions: np.ndarray, yaws: np.ndarray) -> list[int]:
        """Add blocks like :meth:`spawn`, one per row of ``positions`` (k, 3) (m) and ``yaws`` (k,)
        (rad), in one batched PyBullet call (about 15 times cheaper per block); the same bodies,
        in the same order, as k calls of :meth:`spawn`.

        :return: their indices
        """
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        yaws = np.asarray(yaws, dtype=float).reshape(-1)
        if len(positions) != len(yaws):
            raise ValueError(f"spawn_many needs as many yaws as positions, got {len(yaws)} and {len(positions)}")
        if len(positions) < 2:
            return [self.spawn(pos, yaw) for pos, yaw in zip(positions, yaws, strict=True)]
        c = self.world.client
        collision, visual = self._shape()
        bodies = p.createMultiBody(self.spec.mass, collision, visual, batchPositions=positions.tolist(),
                                   useMaximalCoordinates=True, physicsClientId=c)
        # The client learns of only the last body of a batch: without a sync, getNumBodies (and
        # getBodyUniqueId) miss the others. The sync only reads the server's list of bodies.
        p.syncBodyInfo(physicsClientId=c)
        first = len(self.bodies)
        for body, pos, yaw in zip(bodies, positions.tolist(), yaws.tolist(), strict=True):
            p.resetBasePositionAndOrientation(body, pos, p.getQuaternionFromEuler((0, 0, yaw)), physicsClientId=c)
            self._set_up(body)
            self.bodies.append(body)
        return list(range(first, len(self.bodies)))

    def poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Centre positions (n, 3) (m) and quaternions (n, 4) (x, y, z, w) of every block."""
        c = self.world.client
        read, cached = p.getBasePositionAndOrientation, self._frozen_pose
        states = [cached.get(i) or read(b, physicsClientId=c) for i, b in enumerate(self.bodies)]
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

    def sleep(self, indices) -> None:
        """Put blocks to sleep (Bullet deactivation) where they are; contact with anything awake wakes them."""
        c = self.world.client
        for i in indices:
            p.changeDynamics(self.bodies[i], -1, activationState=p.ACTIVATION_STATE_SLEEP, physicsClientId=c)

    def wake(self, indices=None) -> None:
        """Wake blocks (default every block) that are asleep: they are simulated from the next step."""
        c = self.world.client
        for i in range(len(self.bodies)) if indices is None else indices:
            p.changeDynamics(self.bodies[i], -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=c)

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
                self._frozen_pose[i] = p.getBasePositionAndOrientation(self.bodies[i], physicsClientId=c)

    def unfreeze_all(self) -> None:
        """Every block dynamic again, with its true mass and inertia; still asleep until
        :meth:`wake` (or contact) wakes it."""
        c = self.world.client
        mass, inertia = self.spec.mass, self.spec.inertia
        for i in sorted(self.frozen):
            p.setCollisionFilterGroupMask(self.bodies[i], -1, _DEFAULT_GROUP, _ALL, physicsClientId=c)
            p.changeDynamics(self.bodies[i], -1, mass=mass, localInertiaDiagonal=inertia, physicsClientId=c)
        self.frozen = set()
        self._frozen_pose = {}
