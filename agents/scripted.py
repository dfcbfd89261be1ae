"""The scripted expert: pick and place with the report's analytic inverse kinematics.

It reads only the observation and keeps no memory: each step it works out from what it sees
which phase it is in (approach, descend and attach, lift, carry while turning to the layer's
yaw, descend, release, retreat), so it recovers by itself when a block slips or drops.
``python -m agents.scripted --video build.gif`` records it building.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from jenga_gym.envs.jenga_tower import ACTION_SCALES, obs_field
from jenga_gym.kinematics import ArmSpec, UnreachableError, inverse_kinematics

__all__ = ["ScriptedExpert"]

_H = 0.015  # block height (m)
_APPROACH = 0.04  # m above a block's top before going down to it
_CLEARANCE = 0.03  # m between the held block and the tower's top while carrying
_RELEASE_HEIGHT = 0.0012  # m: the block's bottom above its support where the descent aims
# Let go once the block is within this band of heights above its slot (m) and this close in x-y:
# wide enough that a cloned policy, whose height control is good to a millimetre, still meets it.
_RELEASE_BAND = (-0.0005, 0.0025)
_RELEASE_XY = 0.002
_SLOW = 0.004  # m per step in the last centimetres of a descent
_TOWER_RADIUS = 0.09  # m around the target slot inside which the tool keeps above the tower
_Q5_LIMIT = math.pi / 2


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2 * math.pi)


def _rotate_z(v: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


def _yaw_in_range(yaw: float, q1: float) -> float:
    """The tool heading equivalent to ``yaw`` for a block (mod pi) with q5 nearest 0.

    q5 = 90 deg + q1 - yaw must stay in [-90, 90] deg; q5 near 0 leaves room either way."""
    q5 = math.remainder(math.pi / 2 + q1 - yaw, math.pi)
    return math.pi / 2 + q1 - q5


def _q5_margin(yaw: float, q1: float) -> float:
    return _Q5_LIMIT - abs(math.remainder(math.pi / 2 + q1 - yaw, math.pi))


class ScriptedExpert:
    """An analytic pick-and-place policy with Stable-Baselines3's ``predict`` interface.

    :param action_mode: the environment's action mode, ``"cartesian"`` or ``"joint"``
    :param spec: the arm (must match the environment's)
    """

    def __init__(self, action_mode: str = "cartesian", spec: ArmSpec | None = None):
        if action_mode not in ACTION_SCALES:
            raise ValueError(f"action_mode must be one of {sorted(ACTION_SCALES)}, got {action_mode!r}")
        self.action_mode = action_mode
        self.spec = spec or ArmSpec()
        self._scale = ACTION_SCALES[action_mode]

    _YAW_STEP = 0.15  # rad per step

    @classmethod
    def for_env(cls, env) -> "ScriptedExpert":
        """The expert matching an environment (or vector environment) of ``JengaTower-v0``."""
        base = env.unwrapped if hasattr(env, "unwrapped") else env
        mode = base.get_attr("action_mode")[0] if hasattr(base, "get_attr") else base.action_mode
        return cls(mode)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        """Actions for one observation dict or a batch of them (leading axis).

        :return: (actions, state) as Stable-Baselines3 models return them
        """
        obs = observation["observation"] if isinstance(observation, dict) else observation
        obs = np.asarray(obs, dtype=np.float64)
        if obs.ndim == 1:
            return self._act(obs), state
        return np.stack([self._act(o) for o in obs]), state

    # -- one environment ------------------------------------------------------------------
    def _act(self, o: np.ndarray) -> np.ndarray:
        waypoint, yaw, suction, max_step = self._plan(o)
        # One step along the straight line from the commanded tool target to the waypoint.
        command = obs_field(o, "target_tool_position")
        cmd_yaw = math.atan2(*obs_field(o, "target_tool_yaw_cos_sin")[::-1])
        delta = waypoint - command
        norm = float(np.linalg.norm(delta))
        if norm > max_step:
            delta *= max_step / norm
        dyaw = _wrap(yaw - cmd_yaw)
        dyaw = min(max(dyaw, -self._YAW_STEP), self._YAW_STEP)
        if self.action_mode == "cartesian":
            action = np.concatenate([delta, [dyaw]]) / self._scale
        else:
            goal = obs_field(o, "joint_goal")
            action = (self._ik(command + delta, cmd_yaw + dyaw, goal) - goal) / self._scale
            # Scale the joint step as a whole so the tool keeps to the line.
            worst = float(np.max(np.abs(action)))
            if worst > 1.0:
                action /= worst
        action = np.clip(action, -1.0, 1.0)
        return np.append(action, 1.0 if suction else -1.0).astype(np.float32)

    def _ik(self, position: np.ndarray, yaw: float, fallback: np.ndarray) -> np.ndarray:
        try:
            q = inverse_kinematics(tuple(float(v) for v in position), None, spec=self.spec)
        except UnreachableError:
            return fallback
        q5 = math.remainder(math.pi / 2 + q[0] - yaw, 2 * math.pi)
        q[4] = min(max(q5, self.spec.q_min[4]), self.spec.q_max[4])
        return q

    def _plan(self, o: np.ndarray) -> tuple[np.ndarray, float, bool, float]:
        """(tool waypoint (m), tool yaw (rad), suction on, largest step (m)) for this observation."""
        tool = obs_field(o, "tool_position")
        tool_yaw = math.atan2(*obs_field(o, "tool_yaw_cos_sin")[::-1])
        held = obs_field(o, "suction_on_held")[1] > 0.5
        block = obs_field(o, "block_position")
        block_yaw = 0.5 * math.atan2(*obs_field(o, "block_yaw_cos_sin_2")[::-1])
        slot = obs_field(o, "slot_position")
        slot_yaw = 0.5 * math.atan2(*obs_field(o, "slot_yaw_cos_sin_2")[::-1])
        carry_z = slot[2] + _H / 2 + _H + _CLEARANCE  # tool height that keeps the block above the tower
        lift_z = min(carry_z, self._highest_tool_z(tool))  # far out, the arm cannot reach that high
        q1_slot = math.atan2(-slot[0], slot[1])
        fast = float(np.linalg.norm(self._scale[:3]))

        if not held:
            off = slot - block
            turned = abs(math.remainder(block_yaw - slot_yaw, math.pi))
            if math.hypot(off[0], off[1]) < 0.008 and abs(off[2]) < 0.006 and turned < math.radians(5):
                # Released in its slot: back off upwards, vacuum off.
                return np.array([tool[0], tool[1], carry_z + 0.02]), tool_yaw, False, fast
            top = block + np.array([0.0, 0.0, _H / 2])
            q1_pick = math.atan2(-top[0], top[1])
            grasp = self._grasp_offset(block_yaw, slot_yaw, q1_pick, q1_slot)
            yaw = _yaw_in_range(block_yaw + grasp, q1_pick)
            xy_err = math.hypot(*(tool[:2] - top[:2]))
            yaw_err = abs(math.remainder(tool_yaw - yaw, math.pi))
            if xy_err > 0.01 and math.hypot(*(tool[:2] - slot[:2])) < _TOWER_RADIUS:
                # Over the tower (just after a placement): clear its top before moving sideways.
                if tool[2] < carry_z - 0.005:
                    return np.array([tool[0], tool[1], carry_z + 0.005]), tool_yaw, False, fast
                return np.array([top[0], top[1], carry_z + 0.005]), yaw, False, fast
            descending = tool[2] < top[2] + _APPROACH - 0.01
            if xy_err > (0.006 if descending else 0.003) or yaw_err > math.radians(3):
                if descending and xy_err > 0.01:
                    return np.array([tool[0], tool[1], top[2] + _APPROACH + 0.01]), yaw, False, fast
                return np.array([top[0], top[1], top[2] + _APPROACH]), yaw, False, fast
            # Above the block: go down onto it with the vacuum on; contact seals the cup.
            step = fast if tool[2] > top[2] + 0.015 else _SLOW
            return np.array([top[0], top[1], top[2] - 0.004]), yaw, True, step

        # Holding: where must the tool go so that the block lands in its slot?
        # The block sits where the cup sealed: keep that offset, turned to the placing heading.
        offset_in_tool = _rotate_z(block - tool, -tool_yaw)
        block_in_tool = 0.5 * math.atan2(*obs_field(o, "block_yaw_in_tool_cos_sin_2")[::-1])
        place_yaw = _yaw_in_range(slot_yaw - block_in_tool, q1_slot)
        place = slot - _rotate_z(offset_in_tool, place_yaw) + np.array([0.0, 0.0, _RELEASE_HEIGHT])
        xy_err = math.hypot(*(tool[:2] - place[:2]))
        yaw_err = abs(math.remainder(tool_yaw - place_yaw, math.pi))
        descending = tool[2] < carry_z - 0.01 and xy_err < 0.01
        if xy_err > (0.008 if descending else 0.004) or yaw_err > math.radians(2):
            if tool[2] < lift_z - 0.01 and xy_err > 0.01:
                return np.array([tool[0], tool[1], lift_z]), place_yaw, True, fast
            return np.array([place[0], place[1], max(carry_z, place[2])]), place_yaw, True, fast
        miss = slot - block
        if _RELEASE_BAND[0] < -miss[2] < _RELEASE_BAND[1] and math.hypot(miss[0], miss[1]) < _RELEASE_XY:
            return place, place_yaw, False, _SLOW  # let go
        step = fast if tool[2] > place[2] + 0.02 else _SLOW
        return place, place_yaw, True, step

    def _highest_tool_z(self, tool: np.ndarray, margin: float = 0.005) -> float:
        """Highest top-down tool height (m) at the tool's horizontal distance from the base: the
        wrist can be at most sqrt(d2^2 + d3^2 + 2 d2 d3 cos(q3_max)) from joint 2."""
        s = self.spec
        reach = math.sqrt(s.d2**2 + s.d3**2 + 2 * s.d2 * s.d3 * math.cos(s.q_max[2])) - margin
        r = math.hypot(tool[0], tool[1])
        return math.sqrt(max(reach**2 - r**2, 0.0)) + s.d1 - s.d4 - s.d5

    @staticmethod
    def _grasp_offset(block_yaw: float, slot_yaw: float, q1_pick: float, q1_slot: float) -> float:
        """Tool heading relative to the block's long axis at the pick, chosen so that q5 keeps the
        most margin both at the pick and at the slot (one layer parity needs q5 near 80 deg if
        the tool simply follows the long axis)."""
        best, best_margin = 0.0, -math.inf
        for k in range(-18, 18):
            delta = k * math.pi / 36
            margin = min(_q5_margin(block_yaw + delta, q1_pick), _q5_margin(slot_yaw + delta, q1_slot))
            if margin > best_margin + 1e-9:
                best, best_margin = delta, margin
        return best


def main(argv: list[str] | None = None) -> None:
    from agents.evaluate import record_video

    parser = argparse.ArgumentParser(prog="python -m agents.scripted",
                                     description="Run the scripted expert and record it as a GIF or MP4.")
    parser.add_argument("--video", default="expert.gif", help="output .gif or .mp4 (default expert.gif)")
    parser.add_argument("--blocks", type=int, default=3, help="blocks to place, 1..54 (default 3)")
    parser.add_argument("--start-layers", type=int, default=0, help="layers already built (default 0)")
    parser.add_argument("--action-mode", choices=sorted(ACTION_SCALES), default="cartesian")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--every", type=int, default=2, help="keep every N-th step as a frame (default 2)")
    parser.add_argument("--fps", type=int, default=12, help="frames per second of the video (default 12)")
    parser.add_argument("--size", type=int, default=320, help="frame width and height in pixels (default 320)")
    parser.add_argument("--final-frame", help="also save the last frame as a PNG")
    args = parser.parse_args(argv)
    if not 1 <= args.blocks <= 54:
        parser.error(f"--blocks must be in [1, 54], got {args.blocks}")
    max_layers = (54 - args.blocks) // 3
    if not 0 <= args.start_layers <= max_layers:
        parser.error(f"--start-layers must be in [0, {max_layers}] for --blocks {args.blocks}, got {args.start_layers}")
    if args.every < 1 or args.fps < 1 or not 16 <= args.size <= 4096:
        parser.error("--every and --fps must be >= 1 and --size in [16, 4096]")
    env_kwargs = {"blocks_per_episode": args.blocks, "start_layers": args.start_layers, "action_mode": args.action_mode}
    result, frames = record_video("scripted", args.video, env_kwargs, args.seed, fps=args.fps, size=args.size,
                                  frame_every=args.every, final_frame=args.final_frame)
    print(f"placed {result.blocks_placed}/{result.blocks_to_place} blocks in {result.steps} steps, "
          f"{result.sim_time:.1f} s simulated, {result.wall_time:.1f} s wall; success {result.success}, "
          f"collapsed {result.collapsed}")
    print(f"wrote {args.video} ({frames} frames)" + (f" and {args.final_frame}" if args.final_frame else ""))


if __name__ == "__main__":
    main()
