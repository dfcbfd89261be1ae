"""Physics settings of the simulation, with what each one trades."""

from __future__ import annotations

from dataclasses import dataclass

from jenga_gym.validation import is_finite_number, is_int_in

__all__ = ["PhysicsConfig"]


@dataclass(frozen=True)
class PhysicsConfig:
    """How the PyBullet world is stepped (docs/physics.md has the measurements).

    :param time_step: physics step (s). 1/480 keeps a perfect 54-block tower within 0.75 mm
        over 10 s; 1/240 lets it creep 5 mm and is not offered below this.
    :param solver_iterations: constraint solver iterations per step; fewer is faster and softer.
    :param control_frequency: policy steps per simulated second (Hz); each control step runs
        ``round(1 / (control_frequency * time_step))`` physics steps.
    :param block_friction: friction coefficient of a block (and of the table). Bullet multiplies
        the two bodies' coefficients, so block on block sees ``block_friction ** 2``.
    :param dynamic_layers: while a block is handled, only the top ``dynamic_layers`` layers of the
        settled tower stay in the solver; the rest is frozen (static and asleep), which makes a
        step several times cheaper. After every release the whole tower is dynamic again until
        every block rests, so placement, disturbance and collapse are always judged with every
        block dynamic. ``None`` keeps every block dynamic all the time (slowest, most faithful:
        a hard knock on the top then also moves the lower layers at once).
    :param free_air_iterations: solver iterations while the held block is clear (by 2 cm) of
        every other body: only its suction constraint is then in the solver, and it converges in
        a few; ``None`` keeps ``solver_iterations`` throughout.
    :param free_air_cup_collision: whether the cup collides with the block it holds while that
        block is in free air (clear by 2 cm of every other body). ``False`` drops the cup-block
        contact there: the suction constraint alone carries the block (its force in free air is
        the weight plus the inertial load, below 2 N against the 10 N limit, and the block stays
        within 5 um and 0.06 deg of its pose in the cup). Near any body, while pressing a block
        into its support and after a release the contact is always on, so a seal or a push is
        simulated as before. Trade: none measured; ``True`` keeps the contact throughout.
    :param sleep_resting_blocks: put every unheld dynamic block to sleep (Bullet deactivation)
        as soon as the tower has settled (after the reset's settle and once every block rests
        after a release), instead of letting them stay awake for Bullet's 2 s deactivation time.
        A sleeping block wakes on contact with anything awake, and every release and the stand
        test wake every block, so placement, disturbance and collapse are still judged with every
        block dynamic. Trade: a block resting but nudged by less than the solver notices within
        2 s may keep still where Bullet would have let it creep; needs ``sleeping``.
    :param keep_world: keep the PyBullet world and the arm across resets and make only the table and
        the episode's blocks anew (the blocks in one batched call); the arm's joints, servo command,
        the suction and the solver settings are reset explicitly. A kept world uses Bullet's simple
        all-pairs broadphase, which keeps no history, so the same seed gives the same episode
        whatever ran before, and the reset world equals a fresh environment's. Trade: the all-pairs
        test costs up to ~8% of a step on a tall tower (none below ~8 layers); a reset costs
        ~1-4 ms instead of ~12-18 ms. ``False`` builds a fresh world at every reset, with Bullet's
        default tree broadphase (also deterministic; its episodes differ from a kept world's in
        the solver's order of contacts, so in the last bits and then chaotically, not in quality).
    :param release_wakes_tower: a suction change (a release, a grasp) makes the whole tower dynamic and
        awake until every block rests. ``False`` wakes only the blocks left dynamic (the top
        ``dynamic_layers`` layers) and keeps the frozen ones frozen, unless a guard trips: any
        dynamic block resting on the frozen part (or lower than its top) moving faster than 5 mm/s
        makes the whole tower dynamic at once. The stand test of a finished tower always runs with
        every block dynamic. Opt-in: checked against ``"full"`` it changed 2 of 20 whole builds by the
        shipped clone (both lost at 52/54 blocks; results/experiments/top_only_wake), so ``True`` stays the
        default.
    :param sleeping: let resting blocks fall asleep (Bullet deactivation); contact wakes them.
    :param gravity: (m/s^2)
    """

    time_step: float = 1.0 / 480.0
    solver_iterations: int = 50
    control_frequency: float = 24.0
    block_friction: float = 0.7
    dynamic_layers: int | None = 2
    free_air_iterations: int | None = 10
    free_air_cup_collision: bool = False
    sleep_resting_blocks: bool = True
    keep_world: bool = True
    sleeping: bool = True
    release_wakes_tower: bool = True
    gravity: float = 9.81

    def __post_init__(self) -> None:
        if not (is_finite_number(self.time_step) and 1e-4 <= self.time_step <= 1.0 / 240.0):
            raise ValueError(f"time_step must be in [1e-4, 1/240] s, got {self.time_step!r}")
        if not is_int_in(self.solver_iterations, 1, 500):
            raise ValueError(f"solver_iterations must be an int in [1, 500], got {self.solver_iterations!r}")
        if not (is_finite_number(self.control_frequency) and 1.0 <= self.control_frequency <= 0.5 / self.time_step):
            raise ValueError(
                f"control_frequency must be in [1, {0.5 / self.time_step:g}] Hz for time_step {self.time_step:g} s, "
                f"got {self.control_frequency!r}"
            )
        if not (is_finite_number(self.block_friction) and 0.05 <= self.block_friction <= 2.0):
            raise ValueError(f"block_friction must be in [0.05, 2], got {self.block_friction!r}")
        if self.dynamic_layers is not None and not is_int_in(self.dynamic_layers, 1):
            raise ValueError(f"dynamic_layers must be None or an int >= 1, got {self.dynamic_layers!r}")
        if self.free_air_iterations is not None and not is_int_in(self.free_air_iterations, 1, 500):
            raise ValueError(
                f"free_air_iterations must be None or an int in [1, 500], got {self.free_air_iterations!r}")
        for name in ("free_air_cup_collision", "sleep_resting_blocks", "keep_world", "sleeping", "release_wakes_tower"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        if self.sleep_resting_blocks and not self.sleeping:
            raise ValueError("sleep_resting_blocks=True needs sleeping=True (a block that may not sleep cannot be "
                             "put to sleep)")
        if not (is_finite_number(self.gravity) and 0.0 <= self.gravity <= 20.0):
            raise ValueError(f"gravity must be in [0, 20] m/s^2, got {self.gravity!r}")

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return max(1, round(1.0 / (self.control_frequency * self.time_step)))

    @property
    def control_dt(self) -> float:
        """Simulated seconds per control step."""
        return self.substeps * self.time_step

    @classmethod
    def preset(cls, name: str) -> PhysicsConfig:
        """Named fidelity presets: ``"fast"`` (default, every shortcut), ``"full"`` (no shortcut:
        every block dynamic, the full iterations, the cup colliding with its block throughout, no
        explicit sleep), ``"precise"`` (``"full"`` at 1/1000 s: a perfect tower drifts 0.29 mm in
        10 s instead of 0.75 mm). ``keep_world`` is on in all three: it changes no episode."""
        no_shortcut = dict(dynamic_layers=None, free_air_iterations=None, free_air_cup_collision=True,
                           sleep_resting_blocks=False)
        presets = {
            "fast": cls(),
            "full": cls(**no_shortcut),
            "precise": cls(time_step=1.0 / 1000.0, solver_iterations=50, **no_shortcut),
        }
        if name not in presets:
            raise ValueError(f"physics preset must be one of {sorted(presets)}, got {name!r}")
        return presets[name]
