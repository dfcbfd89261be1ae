"""The scripted expert: pick and place with the report's analytic inverse kinematics.

It reads only the observation and keeps no memory: each step it works out from what it sees
which phase it is in (:class:`Phase`: approach, descend and attach, lift, carry while turning to the
layer's yaw, descend, release, retreat), so it recovers by itself when a block slips or drops. The
phase of its last action is :attr:`ScriptedExpert.phase`, so a stalled build says where it stalled. Its
distances and tolerances are the named :class:`ExpertSettings`; the arm, the tower and the
action scales are the environment's (:meth:`ScriptedExpert.for_env`).
``python -m agents.scripted --output build.gif`` records it building.
"""

from __future__ import annotations

import argparse
import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any, NamedTuple

import numpy as np

from agents.cli import EnvKwargsAction
from agents.video import check_video_path, make_video_env, record_video
from jenga_gym.envs.jenga_tower import ACTION_SCALES, OBS_SIZE, obs_field
from jenga_gym.extras import exits_on_missing_extra
from jenga_gym.kinematics import ArmSpec, inverse_kinematics_toward, q5_for_heading
from jenga_gym.sim.scene import FeederConfig
from jenga_gym.tower import TowerLayout
from jenga_gym.validation import is_finite_number, is_int_in

__all__ = ["ExpertSettings", "Phase", "ScriptedExpert", "main"]


@dataclass(frozen=True)
class ExpertSettings:
    """The expert's distances (m) and angles (rad); the defaults are the tuned ones.

    Approach and pick:

    :param approach_height: height above a block's top face where the tool lines up before going down (m)
    :param pick_xy: x-y alignment of the tool over the block's top needed to start going down (m)
    :param pick_xy_descending: x-y alignment needed to keep going down once on the way (m); wider
        than ``pick_xy`` so the descent does not stutter
    :param pick_yaw: heading alignment needed to go down (rad)
    :param press_depth: the descent aims this far below the block's top, so the cup meets it and seals (m)
    :param pick_slow_zone: the last distance above the block's top covered at ``slow_step`` (m)

    Carry and place:

    :param carry_clearance: gap between the held block's bottom and the tower's top while carrying (m)
    :param place_xy: x-y alignment over the placing point needed to start going down (m)
    :param place_xy_descending: x-y alignment needed to keep going down (m)
    :param place_yaw: heading alignment needed to go down (rad)
    :param place_slow_zone: the last distance above the placing point covered at ``slow_step`` (m)
    :param release_height: the descent aims the block's bottom this far above its support (m)
    :param release_band: (low, high): let go once the block's bottom is this far above its slot's (m);
        wide enough that a cloned policy, whose height control is good to a millimetre, still meets it
    :param release_xy: let go only within this x-y distance of the slot (m)

    After a release, and moving about:

    :param placed_xy: a released block within this x-y distance of its slot counts as placed (m)
    :param placed_z: ... and within this height of it (m)
    :param placed_yaw: ... and this heading of it (rad)
    :param retreat_height: after a placement the tool backs off to this far above the carry height (m)
    :param tower_radius: within this x-y distance of the target slot the tool keeps above the tower (m)
    :param tower_clear_margin: leaving the tower, the tool first rises to the carry height plus this,
        and counts as risen once within this below the carry height (m)
    :param off_target_xy: a tool farther than this in x-y from where it goes down moves at a safe height (m)
    :param descent_depth: a tool this far below a travel height counts as on its way down (m)
    :param reapproach_rise: off target on the way down to a block, the tool rises this far above
        ``approach_height`` before moving sideways (m)
    :param slow_step: largest step in the slow zones (m per control step)
    :param reach_margin: the carry height keeps this far inside the arm's reach (m)
    :param grasp_headings: ``grasp="balanced"``: tool headings tried relative to a block's long axis,
        evenly over a half turn
    :param grasp: how the grasp heading is chosen (:meth:`ScriptedExpert._grasp_offset`): ``"balanced"``
        (the default, behind every result so far) or ``"continuous"`` (the same balance, never flipped by the
        feeder's jitter; what a policy cloned in joint mode can copy)
    :param descent: what a tool on its way down (to a block or to a slot) does when it is off line:
        ``"gated"`` (the default, behind every result so far) goes back up to line up again; ``"graded"``
        lines up where it is and keeps going down, the slower the farther off (at full speed within the
        ``*_descending`` alignments, stopped at ``off_target_xy`` or at twice the heading alignment), so
        its action is continuous in the alignment error: what a policy that sees the error only to a
        millimetre or two (from pixels) can copy
    """

    approach_height: float = 0.04
    pick_xy: float = 0.003
    pick_xy_descending: float = 0.006
    pick_yaw: float = math.radians(3)
    press_depth: float = 0.004
    pick_slow_zone: float = 0.015
    carry_clearance: float = 0.03
    place_xy: float = 0.004
    place_xy_descending: float = 0.008
    place_yaw: float = math.radians(2)
    place_slow_zone: float = 0.02
    release_height: float = 0.0012
    release_band: tuple[float, float] = (-0.0005, 0.0025)
    release_xy: float = 0.002
    placed_xy: float = 0.008
    placed_z: float = 0.006
    placed_yaw: float = math.radians(5)
    retreat_height: float = 0.02
    tower_radius: float = 0.09
    tower_clear_margin: float = 0.005
    off_target_xy: float = 0.01
    descent_depth: float = 0.01
    reapproach_rise: float = 0.01
    slow_step: float = 0.004
    reach_margin: float = 0.005
    grasp_headings: int = 36
    grasp: str = "balanced"
    descent: str = "gated"

    _GRASPS = ("balanced", "continuous")
    _DESCENTS = ("gated", "graded")
    _ANGLES = ("pick_yaw", "place_yaw", "placed_yaw")

    @classmethod
    def from_yaml(cls, entry: Mapping[str, Any] | None) -> ExpertSettings:
        """The settings a YAML ``expert:`` entry gives (``None``: the defaults); an unknown key is refused."""
        if entry is None:
            return cls()
        if not isinstance(entry, Mapping):
            raise ValueError(f"expert must be a mapping of ExpertSettings fields, got {entry!r}")
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(entry) - set(known))
        if unknown:
            raise ValueError(f"unknown expert setting(s) {unknown}; valid: {known}")
        return cls(**entry)

    def __post_init__(self) -> None:
        for f in fields(self):
            name, value = f.name, getattr(self, f.name)
            if name == "grasp_headings":
                if not is_int_in(value, 1, 3600):
                    raise ValueError(f"ExpertSettings.grasp_headings must be an int in [1, 3600], got {value!r}")
            elif name == "grasp":
                if value not in self._GRASPS:
                    raise ValueError(f"ExpertSettings.grasp must be one of {list(self._GRASPS)}, got {value!r}")
            elif name == "descent":
                if value not in self._DESCENTS:
                    raise ValueError(f"ExpertSettings.descent must be one of {list(self._DESCENTS)}, got {value!r}")
            elif name == "release_band":
                band = tuple(value)
                if not (len(band) == 2 and all(is_finite_number(v) for v in band)
                        and -0.01 <= band[0] < band[1] <= 0.01):
                    raise ValueError(f"ExpertSettings.release_band must be (low, high) with -0.01 <= low < high "
                                     f"<= 0.01 m, got {value!r}")
                object.__setattr__(self, name, (float(band[0]), float(band[1])))
            elif name in self._ANGLES:
                if not (is_finite_number(value) and 0.0 < value <= math.pi / 2):
                    raise ValueError(f"ExpertSettings.{name} must be an angle in (0, pi/2] rad, got {value!r}")
            elif not (is_finite_number(value) and 0.0 <= value <= 0.5):
                raise ValueError(f"ExpertSettings.{name} must be a distance in [0, 0.5] m, got {value!r}")
        if self.slow_step <= 0.0:
            raise ValueError(f"ExpertSettings.slow_step must be > 0 m, got {self.slow_step!r}")
        if self.descent == "graded":
            for name in ("pick_xy_descending", "place_xy_descending"):
                if not getattr(self, name) < self.off_target_xy:
                    raise ValueError(f"ExpertSettings(descent='graded') slows the descent from {name} to "
                                     f"off_target_xy, so {name} must be < off_target_xy = {self.off_target_xy!r} m, "
                                     f"got {getattr(self, name)!r}")


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2 * math.pi)


def _rotate_z(v: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


def _env_attribute(env, name: str):
    """An attribute of a (possibly wrapped) environment, or of every environment of a vector one."""
    if hasattr(env, "get_attr"):  # SB3 VecEnv or Gymnasium VectorEnv
        values = list(env.get_attr(name))
        if any(v != values[0] for v in values[1:]):
            raise ValueError(f"the environments of this vector env differ in {name!r}; one expert needs one task")
        return values[0]
    return getattr(env.unwrapped, name)


class Phase(enum.Enum):
    """What the expert is doing, as :meth:`ScriptedExpert._plan` works it out from the observation."""

    APPROACH = "approach"  # to the approach height above the block, turning to the grasp heading
    REAPPROACH = "reapproach"  # off the block on the way down: rise before lining up again
    PICK = "pick"  # down onto the block with the vacuum on; contact seals the cup
    LIFT = "lift"  # holding, off the placing point: up to the carry height first
    CARRY = "carry"  # holding: over the slot at the carry height, turning to the placing heading
    PLACE = "place"  # holding, over the slot: down to the release height
    RELEASE = "release"  # in the release band over the slot: vacuum off
    RETREAT = "retreat"  # the block rests in its slot: back off upwards
    CLEAR_TOWER = "clear_tower"  # over the tower after a placement: up clear of its top
    LEAVE_TOWER = "leave_tower"  # clear of the tower's top: over to the next block


class _Plan(NamedTuple):
    """The next waypoint of the tool."""

    waypoint: np.ndarray  # tool position (m)
    yaw: float  # tool heading (rad)
    suction: bool  # vacuum on
    max_step: float  # largest step toward the waypoint (m)
    phase: Phase


class ScriptedExpert:
    """An analytic pick-and-place policy with Stable-Baselines3's ``predict`` interface.

    :param action_mode: the environment's action mode, ``"cartesian"`` or ``"joint"``
    :param spec: the arm; must be the environment's (:meth:`for_env` reads it), default ``ArmSpec()``
    :param layout: the tower; must be the environment's, default ``TowerLayout()``
    :param settings: distances and tolerances, default ``ExpertSettings()``
    :param feeder: the pick station; must be the environment's, default ``FeederConfig()``; only
        ``settings.grasp="continuous"`` reads it
    """

    def __init__(self, action_mode: str = "cartesian", spec: ArmSpec | None = None,
                 layout: TowerLayout | None = None, settings: ExpertSettings | None = None,
                 feeder: FeederConfig | None = None):
        if action_mode not in ACTION_SCALES:
            raise ValueError(f"action_mode must be one of {sorted(ACTION_SCALES)}, got {action_mode!r}")
        for value, cls, what in ((spec, ArmSpec, "spec"), (layout, TowerLayout, "layout"),
                                 (settings, ExpertSettings, "settings"), (feeder, FeederConfig, "feeder")):
            if value is not None and not isinstance(value, cls):
                raise TypeError(f"{what} must be {cls.__name__} or None, got {type(value).__name__}")
        self.action_mode = action_mode
        self.phases: list[Phase] = []  # of the last predict's observations, in order
        self.spec = spec or ArmSpec()
        self.layout = layout or TowerLayout()
        self.settings = settings or ExpertSettings()
        self.feeder = feeder or FeederConfig()
        self._scale = ACTION_SCALES[action_mode]
        self._block_height = self.layout.block.height
        # Step limits of the tool-space plan, as tuned. Position: the norm of the mode's first three
        # action scales (cartesian 26 mm; joint 0.087, joint radians read as metres, which only
        # means "as fast as the joints allow": the joint step is then scaled down as a whole). Yaw:
        # the cartesian action's turn per step, in joint mode too (its scales have no yaw).
        self._max_step = float(np.linalg.norm(self._scale[:3]))
        self._yaw_step = float(ACTION_SCALES["cartesian"][3])
        # q5 folded by the block's half turn lands in [centre - 90, centre + 90] deg of its limits.
        self._q5_centre = 0.5 * (self.spec.q_min[4] + self.spec.q_max[4])

    @classmethod
    def for_env(cls, env, settings: ExpertSettings | None = None) -> ScriptedExpert:
        """The expert for an environment of ``JengaTower-v0`` (wrapped or not) or a vector
        environment of them: its action mode, arm, tower and feeder."""
        return cls(_env_attribute(env, "action_mode"), _env_attribute(env, "arm"),
                   _env_attribute(env, "layout"), settings, _env_attribute(env, "feeder"))

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        """Actions for one observation dict or a batch of them (leading axis).

        :return: (actions, state) as Stable-Baselines3 models return them
        """
        obs = observation["observation"] if isinstance(observation, dict) else observation
        obs = np.asarray(obs, dtype=np.float64)
        if obs.shape[-1] != OBS_SIZE:
            raise ValueError(f"the scripted expert reads the state observation ({OBS_SIZE} values), this one has "
                             f"{obs.shape[-1]}: an image-only obs_mode? 'state+rgbd' has the state and the images")
        self.phases = []
        if obs.ndim == 1:
            return self._act(obs), state
        return np.stack([self._act(o) for o in obs]), state

    @property
    def phase(self) -> Phase | None:
        """The phase of the last action (of the first environment's, for a batch); None before any."""
        return self.phases[0] if self.phases else None

    # -- one environment ------------------------------------------------------------------
    def _act(self, o: np.ndarray) -> np.ndarray:
        waypoint, yaw, suction, max_step, phase = self._plan(o)
        self.phases.append(phase)
        # One step along the straight line from the commanded tool target to the waypoint.
        command = obs_field(o, "target_tool_position")
        cmd_yaw = math.atan2(*obs_field(o, "target_tool_yaw_cos_sin")[::-1])
        delta = waypoint - command
        norm = float(np.linalg.norm(delta))
        if norm > max_step:
            delta *= max_step / norm
        dyaw = _wrap(yaw - cmd_yaw)
        dyaw = min(max(dyaw, -self._yaw_step), self._yaw_step)
        if self.action_mode == "cartesian":
            action = np.concatenate([delta, [dyaw]]) / self._scale
        else:
            goal = obs_field(o, "joint_goal")
            action = (self._ik(command, command + delta, cmd_yaw + dyaw, goal) - goal) / self._scale
            # Scale the joint step as a whole so the tool keeps to the line.
            worst = float(np.max(np.abs(action)))
            if worst > 1.0:
                action /= worst
        action = np.clip(action, -1.0, 1.0)
        return np.append(action, 1.0 if suction else -1.0).astype(np.float32)

    def _ik(self, start: np.ndarray, end: np.ndarray, yaw: float, fallback: np.ndarray) -> np.ndarray:
        """Joint angles of the step from ``start`` toward ``end`` as far as the arm reaches (as the cartesian
        mode steps), the tool at heading ``yaw``; ``fallback`` when ``start`` is out of reach. Without the
        pull-back, a waypoint out of reach (the clearance height over the top layers) stopped the arm."""
        q = inverse_kinematics_toward(start, end, self.spec)
        if q is None:
            return fallback
        q[4] = q5_for_heading(q[0], yaw, self.spec)
        return q

    def _folded_q5(self, yaw: float, q1: float) -> float:
        """q5 for tool heading ``yaw`` at base angle ``q1``, using the block's half turn to bring it
        within 90 deg of the middle of q5's range."""
        return self._q5_centre + math.remainder(math.pi / 2 + q1 - yaw - self._q5_centre, math.pi)

    def _yaw_in_range(self, yaw: float, q1: float) -> float:
        """The tool heading equivalent to ``yaw`` for a block (mod pi) with q5 nearest the middle
        of its range, which leaves room to turn either way."""
        return math.pi / 2 + q1 - self._folded_q5(yaw, q1)

    def _q5_margin(self, yaw: float, q1: float) -> float:
        """How far (rad) the folded q5 for ``yaw`` stays inside q5's limits."""
        q5 = self._folded_q5(yaw, q1)
        return min(self.spec.q_max[4] - q5, q5 - self.spec.q_min[4])

    def _plan(self, o: np.ndarray) -> _Plan:
        """Where the tool goes next for this observation, and in which phase."""
        s, h = self.settings, self._block_height
        tool = obs_field(o, "tool_position")
        tool_yaw = math.atan2(*obs_field(o, "tool_yaw_cos_sin")[::-1])
        held = obs_field(o, "suction_on_held")[1] > 0.5
        block = obs_field(o, "block_position")
        block_yaw = 0.5 * math.atan2(*obs_field(o, "block_yaw_cos_sin_2")[::-1])
        slot = obs_field(o, "slot_position")
        slot_yaw = 0.5 * math.atan2(*obs_field(o, "slot_yaw_cos_sin_2")[::-1])
        carry_z = slot[2] + h / 2 + h + s.carry_clearance  # tool height that keeps the block above the tower
        lift_z = min(carry_z, self._highest_tool_z(tool))  # far out, the arm cannot reach that high
        q1_slot = math.atan2(-slot[0], slot[1])
        fast = self._max_step

        if not held:
            off = slot - block
            turned = abs(math.remainder(block_yaw - slot_yaw, math.pi))
            if math.hypot(off[0], off[1]) < s.placed_xy and abs(off[2]) < s.placed_z and turned < s.placed_yaw:
                # Released in its slot: back off upwards, vacuum off.
                return _Plan(np.array([tool[0], tool[1], carry_z + s.retreat_height]), tool_yaw, False, fast,
                             Phase.RETREAT)
            top = block + np.array([0.0, 0.0, h / 2])
            q1_pick = math.atan2(-top[0], top[1])
            grasp = self._grasp_offset(block_yaw, slot_yaw, q1_pick, q1_slot)
            yaw = self._yaw_in_range(block_yaw + grasp, q1_pick)
            xy_err = math.hypot(*(tool[:2] - top[:2]))
            yaw_err = abs(math.remainder(tool_yaw - yaw, math.pi))
            if xy_err > s.off_target_xy and math.hypot(*(tool[:2] - slot[:2])) < s.tower_radius:
                # Over the tower (just after a placement): clear its top before moving sideways. Over the
                # top layers the clearance height can be out of reach: rise as high as the arm reaches there.
                clear_z = min(carry_z + s.tower_clear_margin, self._highest_tool_z(tool))
                if tool[2] < clear_z - 2 * s.tower_clear_margin:
                    return _Plan(np.array([tool[0], tool[1], clear_z]), tool_yaw, False, fast, Phase.CLEAR_TOWER)
                return _Plan(np.array([top[0], top[1], carry_z + s.tower_clear_margin]), yaw, False, fast,
                             Phase.LEAVE_TOWER)
            descending = tool[2] < top[2] + s.approach_height - s.descent_depth
            speed = 1.0
            if xy_err > (s.pick_xy_descending if descending else s.pick_xy) or yaw_err > s.pick_yaw:
                if descending and xy_err > s.off_target_xy:
                    rise = top[2] + s.approach_height + s.reapproach_rise
                    return _Plan(np.array([tool[0], tool[1], rise]), yaw, False, fast, Phase.REAPPROACH)
                if not (descending and s.descent == "graded"):
                    return _Plan(np.array([top[0], top[1], top[2] + s.approach_height]), yaw, False, fast,
                                 Phase.APPROACH)
                speed = self._descent_speed(xy_err, yaw_err, s.pick_xy_descending, s.pick_yaw)
            # Above the block: go down onto it with the vacuum on; contact seals the cup.
            step = fast if tool[2] > top[2] + s.pick_slow_zone else s.slow_step
            end = self._descend(o, np.array([top[0], top[1], top[2] - s.press_depth]), speed * step)
            return _Plan(end, yaw, True, step, Phase.PICK)

        # Holding: where must the tool go so that the block lands in its slot?
        # The block sits where the cup sealed: keep that offset, turned to the placing heading.
        offset_in_tool = _rotate_z(block - tool, -tool_yaw)
        block_in_tool = 0.5 * math.atan2(*obs_field(o, "block_yaw_in_tool_cos_sin_2")[::-1])
        place_yaw = self._yaw_in_range(slot_yaw - block_in_tool, q1_slot)
        place = slot - _rotate_z(offset_in_tool, place_yaw) + np.array([0.0, 0.0, s.release_height])
        xy_err = math.hypot(*(tool[:2] - place[:2]))
        yaw_err = abs(math.remainder(tool_yaw - place_yaw, math.pi))
        descending = tool[2] < carry_z - s.descent_depth and xy_err < s.off_target_xy
        speed, lined_up = 1.0, True
        if xy_err > (s.place_xy_descending if descending else s.place_xy) or yaw_err > s.place_yaw:
            if tool[2] < lift_z - s.descent_depth and xy_err > s.off_target_xy:
                return _Plan(np.array([tool[0], tool[1], lift_z]), place_yaw, True, fast, Phase.LIFT)
            if not (descending and s.descent == "graded"):
                return _Plan(np.array([place[0], place[1], max(carry_z, place[2])]), place_yaw, True, fast,
                             Phase.CARRY)
            speed, lined_up = self._descent_speed(xy_err, yaw_err, s.place_xy_descending, s.place_yaw), False
        miss = slot - block
        if (lined_up and s.release_band[0] < -miss[2] < s.release_band[1]
                and math.hypot(miss[0], miss[1]) < s.release_xy):
            return _Plan(place, place_yaw, False, s.slow_step, Phase.RELEASE)  # let go
        step = fast if tool[2] > place[2] + s.place_slow_zone else s.slow_step
        return _Plan(self._descend(o, place, speed * step), place_yaw, True, step, Phase.PLACE)

    def _descent_speed(self, xy_err: float, yaw_err: float, xy_ok: float, yaw_ok: float) -> float:
        """``descent="graded"``: the share of the descent's speed kept by a tool this far off line (m, rad):
        1 within ``xy_ok`` and ``yaw_ok``, falling linearly to 0 at ``off_target_xy`` and at twice ``yaw_ok``."""
        by_xy = (self.settings.off_target_xy - xy_err) / (self.settings.off_target_xy - xy_ok)
        by_yaw = 2.0 - yaw_err / yaw_ok
        return min(max(min(by_xy, by_yaw), 0.0), 1.0)

    def _descend(self, o: np.ndarray, end: np.ndarray, most: float) -> np.ndarray:
        """``descent="graded"``: the waypoint toward ``end`` whose height is at most ``most`` (m) below the
        commanded tool's, so x-y lines up at full speed while the height follows at the graded one;
        ``"gated"``: ``end`` itself."""
        if self.settings.descent == "gated":
            return end
        command_z = float(obs_field(o, "target_tool_position")[2])
        return np.array([end[0], end[1], max(end[2], command_z - most)])

    def _highest_tool_z(self, tool: np.ndarray) -> float:
        """Highest top-down tool height (m) at the tool's horizontal distance from the base: the
        wrist can be at most sqrt(d2^2 + d3^2 + 2 d2 d3 cos(q3_max)) from joint 2."""
        s = self.spec
        reach = math.sqrt(s.d2**2 + s.d3**2 + 2 * s.d2 * s.d3 * math.cos(s.q_max[2])) - self.settings.reach_margin
        r = math.hypot(tool[0], tool[1])
        return math.sqrt(max(reach**2 - r**2, 0.0)) + s.d1 - s.d4 - s.d5

    def _grasp_offset(self, block_yaw: float, slot_yaw: float, q1_pick: float, q1_slot: float) -> float:
        """Tool heading relative to the block's long axis at the pick, chosen so that q5 keeps the
        most margin both at the pick and at the slot (one layer parity needs q5 near 80 deg if
        the tool simply follows the long axis).

        ``"balanced"`` tries ``grasp_headings`` headings and keeps the best. Where the two margins tie
        (every other layer, with the feeder's block radial) the feeder's yaw jitter flips that choice
        by about 90 deg of q5, which a cloned policy cannot copy: it averages the two and stalls.
        ``"continuous"`` splits the turn q5 must make between pick and slot evenly (the same balance,
        exactly), taking of its half-turn equivalents the one nearest the turn from the feeder's
        nominal pose, so the jitter moves the grasp smoothly."""
        if self.settings.grasp == "continuous":
            turn = (q1_pick - q1_slot) - (block_yaw - slot_yaw)  # q5 at the pick minus q5 at the slot, mod pi
            fx, fy = self.feeder.position
            nominal = math.remainder(math.atan2(-fx, fy) - q1_slot - (self.feeder.yaw - slot_yaw), math.pi)
            turn = nominal + math.remainder(turn - nominal, math.pi)
            q5_slot = self._q5_centre - turn / 2
            return math.remainder(math.pi / 2 + q1_slot - q5_slot - slot_yaw, math.pi)
        n = self.settings.grasp_headings
        best, best_margin = 0.0, -math.inf
        for k in range(-(n // 2), n - n // 2):
            delta = k * math.pi / n
            margin = min(self._q5_margin(block_yaw + delta, q1_pick), self._q5_margin(slot_yaw + delta, q1_slot))
            if margin > best_margin + 1e-9:  # ties keep the first, smallest turn
                best, best_margin = delta, margin
        return best


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m agents.scripted",
        description="Run the scripted expert for one episode and record it as a GIF or MP4.")
    parser.add_argument("--output", "--video", dest="output", default="expert.gif", metavar="PATH",
                        help="the video to write, .gif or .mp4 (default expert.gif); --video is the same flag")
    parser.add_argument("--env-kwargs", nargs="*", action=EnvKwargsAction, default={}, metavar="KEY:VALUE",
                        help="environment arguments, e.g. blocks_per_episode:54 start_layers:0 action_mode:joint "
                             "(defaults here: blocks_per_episode:3 start_layers:0)")
    parser.add_argument("--blocks", type=int, metavar="N",
                        help="the same as --env-kwargs blocks_per_episode:N (default 3)")
    parser.add_argument("--start-layers", type=int, metavar="N",
                        help="the same as --env-kwargs start_layers:N (default 0)")
    parser.add_argument("--action-mode", choices=sorted(ACTION_SCALES), metavar="MODE",
                        help="the same as --env-kwargs action_mode:MODE, cartesian (default) or joint")
    parser.add_argument("--seed", type=int, default=0, help="seed of the episode (default 0)")
    parser.add_argument("--frame-every", type=int, default=2, metavar="N",
                        help="keep every N-th step as a frame (default 2)")
    parser.add_argument("--fps", type=int, default=12, help="frames per second of the video (default 12)")
    parser.add_argument("--size", type=int, default=320, help="frame width and height in pixels (default 320)")
    parser.add_argument("--final-frame", metavar="PATH", help="also save the last frame as a PNG")
    return parser


def _env_kwargs(parser: argparse.ArgumentParser, args: argparse.Namespace) -> dict:
    """``--env-kwargs`` over this command's defaults, and the alias flags over both."""
    kwargs = {"blocks_per_episode": 3, "start_layers": 0, **args.env_kwargs}
    aliases = (("--blocks", args.blocks, "blocks_per_episode"), ("--start-layers", args.start_layers, "start_layers"),
               ("--action-mode", args.action_mode, "action_mode"))
    for flag, value, key in aliases:
        if value is None:
            continue
        if key in args.env_kwargs and args.env_kwargs[key] != value:
            parser.error(f"{flag} {value} contradicts --env-kwargs {key}:{args.env_kwargs[key]}")
        kwargs[key] = value
    return kwargs


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python -m agents.scripted``: record one episode of the expert; prints what it did.

    :return: the exit code, 0 (bad arguments exit with 2 through argparse)
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.frame_every < 1 or args.fps < 1 or not 16 <= args.size <= 4096:
        parser.error("--frame-every and --fps must be >= 1 and --size in [16, 4096]")
    try:
        check_video_path(args.output)
    except ValueError as exc:
        parser.error(f"--output: {exc}")
    env_kwargs = _env_kwargs(parser, args)
    try:
        env = make_video_env(env_kwargs, size=args.size)
    except (TypeError, ValueError) as exc:  # unknown or out-of-range environment arguments
        parser.error(f"environment arguments {env_kwargs}: {exc}")
    expert = ScriptedExpert.for_env(env)
    try:
        recorded = record_video(expert, env, args.output, args.seed, fps=args.fps,
                                frame_every=args.frame_every, final_frame=args.final_frame)
    finally:
        env.close()
    episode = recorded.episode
    stalled = "" if episode.success or episode.collapsed else f" (last phase: {expert.phase.value})"
    print(f"placed {episode.blocks_placed}/{episode.blocks_to_place} blocks in {episode.steps} steps, "
          f"{episode.sim_time:.1f} s simulated, {episode.wall_time:.1f} s wall; success {episode.success}, "
          f"collapsed {episode.collapsed}{stalled}")
    print(f"wrote {args.output} ({recorded.frames} frames)" + (f" and {args.final_frame}" if args.final_frame else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
