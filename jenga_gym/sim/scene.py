"""The whole scene: world, arm, suction, blocks, the feeder, and when to freeze the tower."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jenga_gym.kinematics import ArmSpec
from jenga_gym.sim.arm import Arm
from jenga_gym.sim.blocks import Blocks
from jenga_gym.sim.camera import CameraConfig, CameraRig
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.sim.suction import Suction
from jenga_gym.sim.world import World
from jenga_gym.tower import TowerLayout
from jenga_gym.validation import is_finite_number

__all__ = ["FeederConfig", "JengaScene", "SceneState"]

_REST_ANGULAR_SPEED = 0.1  # rad/s: 3.75 mm/s at a block's end
# Seeded noise of the blocks of a pre-built tower: well inside the 0.8 mm gap.
_BUILT_NOISE_XY = 0.0003
_BUILT_NOISE_YAW = math.radians(0.3)
_SETTLE_TIME = 0.05  # s of physics letting a pre-built tower's contacts form
# m around a held block inside which another body brings back the full solver iterations:
# more than a control step's travel at full speed (0.36 m/s x 1/24 s = 15 mm).
_FREE_AIR_MARGIN = 0.02
# With release_wakes_tower off, a dynamic block on the frozen part moving faster than this (m/s; the success
# definition's rest speed), or this far (m) from where it was at the release, wakes the whole tower: a knock
# that stops within one control step still shows as a shift.
_GUARD_SPEED = 0.005
_GUARD_SHIFT = 0.0005


@dataclass(frozen=True)
class FeederConfig:
    """The pick station: the next block lies flat on the table here.

    :param position: nominal centre of the block on the table (x, y) (m)
    :param yaw: nominal heading of its long axis (rad); default radial, pointing at the base
    :param jitter_xy: half-width of the uniform position jitter (m)
    :param jitter_yaw: half-width of the uniform yaw jitter (rad)
    """

    position: tuple[float, float] = (-0.25, 0.25)
    yaw: float = math.atan2(0.25, -0.25)
    jitter_xy: float = 0.01
    jitter_yaw: float = math.radians(15.0)

    def __post_init__(self) -> None:
        if not (is_finite_number(self.jitter_xy) and 0.0 <= self.jitter_xy <= 0.03):
            raise ValueError(f"feeder jitter_xy must be in [0, 0.03] m, got {self.jitter_xy!r}")
        finite_yaw = is_finite_number(self.jitter_yaw)
        if not (finite_yaw and 0.0 <= self.jitter_yaw <= math.radians(45)):
            shown = f"{math.degrees(self.jitter_yaw)!r} deg" if finite_yaw else repr(self.jitter_yaw)
            raise ValueError(f"feeder jitter_yaw must be in [0, 45] deg, got {shown}")
        try:
            position = tuple(float(v) for v in self.position)
        except (TypeError, ValueError):
            position = ()
        if len(position) != 2 or not all(math.isfinite(v) for v in position):
            raise ValueError(f"feeder position must be two finite numbers (m), got {self.position!r}")
        # A list (as JSON gives) becomes a tuple: the config stays immutable and hashable.
        object.__setattr__(self, "position", position)
        if not is_finite_number(self.yaw):
            raise ValueError(f"feeder yaw must be a finite angle (rad), got {self.yaw!r}")


@dataclass(slots=True)
class SceneState:
    """What the environment reads of the scene after a step (SI units, world frame).

    :param q: joint angles (rad)
    :param qd: joint speeds (rad/s)
    :param joint_goal: the servos' commanded goal (rad)
    :param tool_position: tool tip, frame {E} (m)
    :param tool_quaternion: frame {E}'s orientation (x, y, z, w)
    :param block_positions: every block's centre, shape (n, 3) (m)
    :param block_quaternions: every block's orientation, shape (n, 4)
    :param block_velocity: the asked-for block's linear velocity (m/s)
    :param suction_on: the vacuum is on
    :param held: the held block's index, or None
    """

    q: np.ndarray
    qd: np.ndarray
    joint_goal: np.ndarray
    tool_position: np.ndarray
    tool_quaternion: np.ndarray
    block_positions: np.ndarray
    block_quaternions: np.ndarray
    block_velocity: np.ndarray
    suction_on: bool
    held: int | None


class JengaScene:
    """The arm, its suction cup and the blocks, stepped at the control rate.

    Freezing (``PhysicsConfig.dynamic_layers``): while a block is handled, tower blocks more than
    ``dynamic_layers`` layers below the top are static. Each release wakes the whole tower, which
    then stays dynamic until every block rests, so whatever the release did is simulated with
    every block in the solver. Once it rests, the blocks left dynamic are put to sleep
    (``PhysicsConfig.sleep_resting_blocks``) until contact, the next release or the stand test
    wakes them.

    :param spec: the arm
    :param layout: the tower
    :param physics: physics settings
    :param feeder: the pick station
    :param gui: open PyBullet's GUI
    :param rest_speed: a block slower than this (m/s), and turning slower than 0.1 rad/s, rests;
        the tower is frozen again once every block rests. The environment passes its success
        definition's rest speed, so the freezing and the judging of a placement agree.
    :param release_steps: control steps the vacuum takes to let go (:class:`Suction`)
    """

    def __init__(self, spec: ArmSpec | None = None, layout: TowerLayout | None = None,
                 physics: PhysicsConfig | None = None, feeder: FeederConfig | None = None, gui: bool = False,
                 rest_speed: float = 0.005, release_steps: int = 1):
        if not (is_finite_number(rest_speed) and 0.0 < rest_speed <= 0.1):
            raise ValueError(f"rest_speed must be in (0, 0.1] m/s, got {rest_speed!r}")
        self.spec = spec or ArmSpec()
        self.layout = layout or TowerLayout()
        self.physics = physics or PhysicsConfig()
        self.feeder = feeder or FeederConfig()
        self.rest_speed = float(rest_speed)
        self.world = World(self.physics, gui=gui)
        self.arm = Arm(self.world, self.spec)
        self.blocks = Blocks(self.world, self.layout.block)
        self.suction = Suction(self.arm, self.blocks, release_steps=release_steps)
        self.settling = False
        self.tower_blocks: set[int] = set()  # placed blocks: the only ones ever frozen
        self._guard_start = np.zeros((0, 3))  # block positions at the last top-only wake
        self.cameras: CameraRig | None = None  # of the observation; attach_cameras sets them

    # -- episode set-up -------------------------------------------------------------------
    def reset(self, rng: np.random.Generator, built_blocks: int, arm_q: np.ndarray) -> None:
        """The world of a new episode: the arm at rest at ``arm_q``, the first ``built_blocks``
        slots of the tower filled (with sub-millimetre seeded noise) and settled.

        With ``PhysicsConfig.keep_world`` the world and the arm are made once and kept: every block
        and the table are removed (last first), the table and the tower's blocks (in one batched
        call) made anew, and the arm's joints, servo command, suction and solver settings reset.
        Otherwise (and at the first reset) the world is made fresh. Either way the world is the
        same for the same arguments, whatever ran before.
        """
        if not 0 <= built_blocks <= self.layout.n_blocks:
            raise ValueError(f"built_blocks must be in [0, {self.layout.n_blocks}], got {built_blocks}")
        self.suction.reset()  # first: its constraint and cup filter refer to a block of the old world
        if self.physics.keep_world and self.arm.body >= 0:
            self.blocks.remove_all()
            # The table too: its contact caches with the arm would outlive the episode, and the
            # order of the world's contact manifolds (which the solver follows) with them.
            self.world.remove_table()
            self.world.restart()
            self.arm.reset(arm_q)
        else:
            self.world.reset()
            self.blocks.clear()
            self.arm.load(arm_q)
        self.world.add_table()  # after the arm in both cases: the same order of bodies
        self.arm.hold()
        self.tower_blocks = set(range(built_blocks))
        centres = np.zeros((built_blocks, 3))
        yaws = np.zeros(built_blocks)
        for slot in range(built_blocks):  # the random draws in the order of the slots
            centre, yaw = self.layout.block_center(*self.layout.slot_of(slot))
            centre[:2] += rng.uniform(-_BUILT_NOISE_XY, _BUILT_NOISE_XY, size=2)
            centres[slot] = centre
            yaws[slot] = yaw + rng.uniform(-_BUILT_NOISE_YAW, _BUILT_NOISE_YAW)
        self.blocks.spawn_many(centres, yaws)
        # Freeze first: the layers that will be frozen anyway need not settle.
        self._freeze_settled()
        for _ in range(max(1, round(_SETTLE_TIME / self.physics.time_step))):
            self.world.step()
        self.world.sim_time = 0.0
        self.settling = False
        self._freeze_settled()
        self._sleep_resting()

    def present_block(self, rng: np.random.Generator) -> int:
        """The feeder puts the next block on the table. :return: its index"""
        f = self.feeder
        xy = np.asarray(f.position) + rng.uniform(-f.jitter_xy, f.jitter_xy, size=2)
        yaw = f.yaw + rng.uniform(-f.jitter_yaw, f.jitter_yaw)
        h = self.layout.block.height
        return self.blocks.spawn((xy[0], xy[1], h / 2 + 1e-5), yaw)

    def present_block_in_cup(self, arm_q: np.ndarray, block_yaw: float) -> int:
        """Start with a block already held: the arm at ``arm_q`` (reset time only) and a block
        of heading ``block_yaw`` sealed under its cup. :return: its index"""
        self.arm.reset(arm_q)
        tool, _ = self.arm.tool_pose()
        h = self.layout.block.height
        index = self.blocks.spawn((tool[0], tool[1], tool[2] - h / 2), block_yaw)
        self.suction.set(True)
        self.suction.attach(index)
        return index

    # -- reading ---------------------------------------------------------------------------
    def read(self, block: int) -> SceneState:
        """The arm, the suction and every block now, with block ``block``'s velocity."""
        q, qd = self.arm.joint_state()
        tool_position, tool_quaternion = self.arm.tool_pose()
        positions, quaternions = self.blocks.poses()
        v, _ = self.blocks.velocities([block])
        return SceneState(q, qd, self.arm.goal, tool_position, tool_quaternion, positions, quaternions, v[0],
                          self.suction.on, self.suction.held)

    def block_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Every block's centre (n, 3) (m) and quaternion (n, 4) (x, y, z, w)."""
        return self.blocks.poses()

    @property
    def held(self) -> int | None:
        """The index of the block in the cup, or None."""
        return self.suction.held

    @property
    def sim_time(self) -> float:
        """Simulated time since the episode's start (s)."""
        return self.world.sim_time

    def render(self, width: int, height: int) -> np.ndarray:
        """An RGB frame (height, width, 3) of the scene's camera."""
        return self.world.render(width, height)

    def attach_cameras(self, cameras: tuple[CameraConfig, ...], renderer: str = "auto") -> CameraRig:
        """The cameras of the observation (:mod:`jenga_gym.sim.camera`), rendered by :meth:`camera_images`."""
        self.cameras = CameraRig(self.world.client, cameras, renderer)
        return self.cameras

    def camera_images(self, state: SceneState, rgb: bool, depth: bool) -> dict[str, np.ndarray]:
        """Every attached camera's images of the scene as ``state`` has it (the wrist camera follows its tool)."""
        return self.cameras.render(state.tool_position, state.tool_quaternion, rgb, depth)

    # -- stepping -------------------------------------------------------------------------
    def step(self, q_goal: np.ndarray, suction_on: bool) -> None:
        """One control step: new servo goal and vacuum command, then the physics steps."""
        self.arm.set_goal(q_goal)
        if self.suction.set(suction_on):
            if self.physics.release_wakes_tower or not self.blocks.frozen:
                self._wake_tower()
            else:
                self._wake_top()
        cfg = self.physics
        self._choose_solver_iterations()
        arm, world, suction = self.arm, self.world, self.suction
        command, physics_step = arm.command, world.step
        for setpoint in arm.plan_substeps(cfg.substeps, cfg.time_step):
            command(setpoint)
            physics_step()
            if suction.on and suction.held is None:
                touched = suction.touched_block()
                if touched is not None:
                    if touched in self.blocks.frozen:
                        self._wake_tower()  # a frozen block cannot be held: the whole tower joins in
                    suction.attach(touched)
        if self.settling and self.blocks.frozen and self._guard_tripped():
            self._wake_tower()  # simulated whole from the next step on, before its rest is judged
        elif self.settling and self.all_at_rest():
            self.settling = False
            self._freeze_settled()
            self._sleep_resting()

    def _wake_top(self) -> None:
        """Wake the dynamic blocks only (``PhysicsConfig.release_wakes_tower`` off); the frozen part
        stays frozen while :meth:`_guard_tripped` finds nothing moving on it."""
        self.blocks.wake([i for i in range(len(self.blocks)) if i not in self.blocks.frozen])
        self.settling = True
        self._guard_start = self.blocks.poses()[0]

    def _guard_tripped(self) -> bool:
        """Whether a dynamic block by the tower resting on its frozen part, or lower than its top, moves
        faster than ``_GUARD_SPEED`` or has shifted ``_GUARD_SHIFT`` since the release (a block new since
        then counts as shifted): then the frozen blocks may be moving too, and must be simulated."""
        frozen = self.blocks.frozen
        positions, _ = self.blocks.poses()
        frozen_top = max(positions[i, 2] for i in frozen)
        # Over the tower's footprint (by a block's length: a block falling beside it counts), not the feeder's.
        x0, x1, y0, y1 = self.layout.footprint()
        reach = self.layout.block.length
        over = ((positions[:, 0] > x0 - reach) & (positions[:, 0] < x1 + reach)
                & (positions[:, 1] > y0 - reach) & (positions[:, 1] < y1 + reach))
        watched = [i for i in range(len(positions))
                   if over[i] and i not in frozen and i != self.suction.held
                   and positions[i, 2] < frozen_top + 1.5 * self.layout.block.height]
        if not watched:
            return False
        v, _ = self.blocks.velocities(watched)
        start = self._guard_start
        shift = [np.linalg.norm(positions[i] - start[i]) if i < len(start) else np.inf for i in watched]
        return bool(np.any(np.linalg.norm(v, axis=1) > _GUARD_SPEED) or max(shift) > _GUARD_SHIFT)

    def _choose_solver_iterations(self) -> None:
        """Fewer solver iterations, and no cup-block contact, while the held block is in free air.

        The iterations are there for the stack's contacts; a block carried clear of everything
        only has its suction constraint in the solver, which converges in a few. Anything within
        ``_FREE_AIR_MARGIN`` of the held block (a neighbour, the tower, the table) brings the full
        count, and the cup's contact with the block (``PhysicsConfig.free_air_cup_collision``),
        back before contact can happen within the step.
        """
        cfg = self.physics
        want = cfg.solver_iterations
        held = self.suction.held
        free_air = False
        if held is not None and (cfg.free_air_iterations is not None or not cfg.free_air_cup_collision):
            free_air = not self.world.bodies_near(self.blocks.bodies[held], _FREE_AIR_MARGIN, ignore=(self.arm.body,))
        if free_air and cfg.free_air_iterations is not None:
            want = min(cfg.free_air_iterations, want)
        self.world.set_solver_iterations(want)
        if held is not None and not cfg.free_air_cup_collision:
            self.suction.set_cup_collision(not free_air)

    def stand(self, duration: float) -> None:
        """Let everything run for ``duration`` s with every block dynamic and awake, the arm holding still."""
        self._wake_tower()
        self.world.set_solver_iterations(self.physics.solver_iterations)
        setpoint = self.arm.setpoint
        self.arm.setpoint_velocity = np.zeros(5)
        for _ in range(round(duration / self.physics.time_step)):
            self.arm.command(setpoint)
            self.world.step()

    def all_at_rest(self) -> bool:
        """Every block slower than ``rest_speed`` and turning slower than 0.1 rad/s."""
        if not self.blocks.bodies:
            return True
        v, w = self.blocks.velocities()
        return bool(np.all(np.linalg.norm(v, axis=1) < self.rest_speed)
                    and np.all(np.linalg.norm(w, axis=1) < _REST_ANGULAR_SPEED))

    def add_to_tower(self, index: int) -> None:
        """Count a placed block as part of the tower (which may then be frozen when settled)."""
        self.tower_blocks.add(index)

    def _wake_tower(self) -> None:
        """Every block dynamic and awake (frozen or asleep, by Bullet or by ``_sleep_resting``),
        each woken once."""
        if self.blocks.frozen:
            self.blocks.unfreeze_all()  # dynamic again, still asleep
        self.blocks.wake()
        self.settling = True

    def _sleep_resting(self) -> None:
        """Put every unheld dynamic block to sleep once the tower has settled
        (``PhysicsConfig.sleep_resting_blocks``); contact with anything awake wakes them."""
        if not self.physics.sleep_resting_blocks:
            return
        held, frozen = self.suction.held, self.blocks.frozen
        self.blocks.sleep([i for i in range(len(self.blocks)) if i != held and i not in frozen])

    def _freeze_settled(self) -> None:
        """Freeze the tower's blocks more than ``dynamic_layers`` layers below its top."""
        layers = self.physics.dynamic_layers
        if layers is None or not self.tower_blocks:
            return
        positions, _ = self.blocks.poses()
        in_tower = np.zeros(len(positions), dtype=bool)
        in_tower[sorted(self.tower_blocks)] = True
        if self.suction.held is not None:
            in_tower[self.suction.held] = False
        if not np.any(in_tower):
            return
        h = self.layout.block.height
        top = positions[in_tower, 2].max()
        below = in_tower & (positions[:, 2] < top - (layers - 0.5) * h)
        self.blocks.freeze(np.flatnonzero(below))

    def close(self) -> None:
        if self.cameras is not None:
            self.cameras.close()
        self.world.close()
