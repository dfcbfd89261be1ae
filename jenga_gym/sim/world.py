"""The PyBullet client: one per environment. Every other sim module goes through it."""

from __future__ import annotations

import math
import os

import numpy as np
import pybullet as p

from jenga_gym.sim.camera import SCENE_CAMERA
from jenga_gym.sim.config import PhysicsConfig

__all__ = ["World", "Camera"]

TABLE_HALF_EXTENTS = (0.6, 0.6, 0.02)  # m: the table top is z = 0


class Camera:
    """A fixed camera looking at the arm, the feeder and the tower, framed so that the tower fills
    about a third of the height and its 18 layers can be told apart at 320 px.

    :param eye: camera position (m)
    :param target: point looked at (m)
    :param fov: vertical field of view (deg)
    """

    def __init__(self, eye=SCENE_CAMERA.eye, target=SCENE_CAMERA.target, fov: float = math.degrees(SCENE_CAMERA.fov)):
        self.view = p.computeViewMatrix(eye, target, (0, 0, 1))
        self.fov = fov

    def render(self, client: int, width: int, height: int) -> np.ndarray:
        projection = p.computeProjectionMatrixFOV(self.fov, width / height, 0.02, 5.0)
        _, _, rgba, _, _ = p.getCameraImage(
            width, height, self.view, projection, renderer=p.ER_TINY_RENDERER, physicsClientId=client
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[..., :3].copy()


class World:
    """A PyBullet physics client with the table, stepped with :class:`PhysicsConfig`.

    :param physics: time step, solver settings, friction
    :param gui: open the PyBullet GUI instead of DIRECT (needs a display)
    """

    def __init__(self, physics: PhysicsConfig | None = None, gui: bool = False):
        self.physics = physics or PhysicsConfig()
        if gui and not os.environ.get("DISPLAY"):
            # PyBullet's GUI ends the whole process when it finds no X server: refuse first.
            raise RuntimeError("render_mode='human' opens the PyBullet GUI, which needs a display; $DISPLAY is not set")
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        if self.client < 0:
            raise RuntimeError("could not connect to PyBullet" + (" GUI (is there a display?)" if gui else ""))
        self.gui = gui
        self.sim_time = 0.0
        self.camera = Camera()
        self.table = -1

    def reset(self) -> None:
        """Empty the world and set up its physics again (the table comes with :meth:`add_table`)."""
        c = self.client
        # A world kept across resets (PhysicsConfig.keep_world) uses the simple (all-pairs)
        # broadphase, which keeps no history: it drops a pair as soon as two boxes part, and a
        # removed body's slot goes to the next one made. Bullet's default tree broadphase drops
        # stale pairs a few per step from a cursor that outlives the bodies, so a kept world
        # drifted in the last bits after long episodes. The all-pairs test costs up to ~8% of a
        # step with a tall tower, so a world made fresh at every reset keeps the tree.
        flags = p.RESET_USE_SIMPLE_BROADPHASE if self.physics.keep_world else 0
        p.resetSimulation(flags, physicsClientId=c)
        cfg = self.physics
        p.setPhysicsEngineParameter(
            fixedTimeStep=cfg.time_step,
            warmStartingFactor=1.0,  # needed for tall stacks (docs/physics.md)
            deterministicOverlappingPairs=1,
            physicsClientId=c,
        )
        self.restart()  # the solver's iterations and the clock
        p.setGravity(0, 0, -cfg.gravity, physicsClientId=c)
        self._table_shapes = (
            p.createCollisionShape(p.GEOM_BOX, halfExtents=TABLE_HALF_EXTENTS, physicsClientId=c),
            p.createVisualShape(p.GEOM_BOX, halfExtents=TABLE_HALF_EXTENTS, rgbaColor=(0.55, 0.6, 0.65, 1),
                                physicsClientId=c),
        )
        self.table = -1

    def add_table(self) -> None:
        """Put the table in (its top is z = 0)."""
        c = self.client
        self.table = p.createMultiBody(
            0, *self._table_shapes, basePosition=(0, 0.1, -TABLE_HALF_EXTENTS[2]), physicsClientId=c
        )
        p.changeDynamics(self.table, -1, lateralFriction=self.physics.block_friction, restitution=0.0,
                         physicsClientId=c)

    def remove_table(self) -> None:
        """Take the table out, and with it every contact cache it had with the arm (a kept world
        then starts from the same state as a fresh one)."""
        if self.table >= 0:
            p.removeBody(self.table, physicsClientId=self.client)
            self.table = -1

    def restart(self) -> None:
        """The clock and the solver's iterations back to their start: a kept world's reset (the bodies
        stay), and part of :meth:`reset`."""
        p.setPhysicsEngineParameter(numSolverIterations=self.physics.solver_iterations, physicsClientId=self.client)
        self._solver_iterations = self.physics.solver_iterations
        self.sim_time = 0.0

    def set_solver_iterations(self, iterations: int) -> None:
        """Change the solver's iterations (a cheap call, made only when the number changes)."""
        if iterations != self._solver_iterations:
            p.setPhysicsEngineParameter(numSolverIterations=iterations, physicsClientId=self.client)
            self._solver_iterations = iterations

    def bodies_near(self, body: int, margin: float, ignore: tuple[int, ...] = ()) -> bool:
        """Whether any other body's bounding box comes within ``margin`` (m) of ``body``'s."""
        lo, hi = p.getAABB(body, physicsClientId=self.client)
        found = p.getOverlappingObjects([v - margin for v in lo], [v + margin for v in hi],
                                        physicsClientId=self.client) or ()
        return any(other != body and other not in ignore for other, _ in found)

    def step(self) -> None:
        p.stepSimulation(physicsClientId=self.client)
        self.sim_time += self.physics.time_step

    def render(self, width: int = 480, height: int = 480) -> np.ndarray:
        """An RGB frame (height, width, 3) uint8 from the fixed camera."""
        return self.camera.render(self.client, width, height)

    @property
    def connected(self) -> bool:
        return self.client >= 0 and p.isConnected(self.client)

    def close(self) -> None:
        if self.client >= 0:
            if p.isConnected(self.client):
                p.disconnect(self.client)
            self.client = -1
