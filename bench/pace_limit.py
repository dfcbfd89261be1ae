"""How fast can this arm build the tower at all? The servo limits' lower bound on control steps per block,
beside the scripted expert's measured pace.

Each block is a cycle: from where the last block was released (the home pose for the first) to the feeder,
where the cup picks the block up, then to the block's slot, where it lets go. The bound takes the fastest
motion the servos allow for each leg, joint by joint (each joint's own trapezoid from rest to rest with its
speed limit, ``ArmSpec.velocity_limits``, and the servo acceleration limit, ``Arm.max_acceleration``; the
slowest joint sets the leg's time), and one control step each to grasp and to release. It ignores what
really costs time (clearing the tower, the suction contact, the block settling), so no controller can beat
it: it is a floor, not a target. The pick heading of the tool is chosen per block to make the cycle
shortest (the cup holds the block at any heading; the block's half-turn symmetry folds q5 into range).

The cartesian action mode has a second floor of its own: an action moves the tool target at most 15 mm
along each axis and turns it 0.15 rad per control step (``ACTION_SCALES``), so a straight leg takes at least
its largest per-axis distance over that step (the Chebyshev distance). Its bound takes the same cycle, each
leg a straight line at the action limit (through the tower if need be), each leg at least as long as the
servos allow.

The expert's pace is measured in the same run: the scripted expert building ``--blocks`` blocks in cartesian
mode (default a whole tower from layer 0), with its steps per block in each of its phases (``Phase``) and
the share of them at the action limit.

Run: ``python bench/pace_limit.py [--blocks 54] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import inspect
import math
import sys

import common  # also puts the checkout on sys.path
import numpy as np

from jenga_gym.envs.controllers import ACTION_SCALES
from jenga_gym.envs.jenga_tower import (
    HOME_TOOL,  # m: where an episode starts
    JengaTowerEnv,
)
from jenga_gym.kinematics import ArmSpec, forward_kinematics, inverse_kinematics
from jenga_gym.sim.arm import Arm
from jenga_gym.sim.scene import FeederConfig
from jenga_gym.tower import TowerLayout

CONTROL_HZ = float(JengaTowerEnv.metadata["render_fps"])  # the env's control rate
MAX_ACCELERATION = inspect.signature(Arm).parameters["max_acceleration"].default  # rad/s^2, the servos' default
HEADINGS = np.radians(np.arange(0.0, 180.0, 2.5))  # candidate pick headings of the tool


def rest_to_rest_time(distance: np.ndarray, v_max: np.ndarray, a_max: float) -> np.ndarray:
    """Shortest time (s) to turn a joint by ``distance`` (rad) from rest to rest under a speed and an
    acceleration limit: a trapezoid, or a triangle when the speed limit is never reached."""
    distance = np.abs(distance)
    triangle = 2.0 * np.sqrt(distance / a_max)
    trapezoid = distance / v_max + v_max / a_max
    return np.where(distance < v_max**2 / a_max, triangle, trapezoid)


def leg_time(q_from: np.ndarray, q_to: np.ndarray, v_max: np.ndarray, a_max: float) -> np.ndarray:
    """Shortest time (s) of a move between joint configurations (..., 5): the slowest joint's."""
    return rest_to_rest_time(q_to - q_from, v_max, a_max).max(axis=-1)


def _cheapest_cycles(spec: ArmSpec, layout: TowerLayout, feeder: FeederConfig, leg) -> list[float]:
    """Each block's cycle in build order (from where the last block was released, or home, to the feeder's
    block, then to its slot), at the pick heading that makes ``leg(q_from, q_to)`` (the cost of a move
    between joint configurations (..., 5)) summed over the two legs least."""
    pick = np.array([*feeder.position, layout.block.height])  # the cup on the top face of the block on the table
    feeder_yaw = math.atan2(feeder.position[1], feeder.position[0])  # the block's long axis points at the base
    q_pick = inverse_kinematics(np.broadcast_to(pick, (len(HEADINGS), 3)), yaw=HEADINGS, spec=spec)
    here = np.broadcast_to(inverse_kinematics(HOME_TOOL, yaw=0.0, spec=spec), (len(HEADINGS), 5))
    costs = []
    for layer in range(layout.n_layers):
        for index in range(layout.blocks_per_layer):
            position, slot_yaw = layout.slot_pose(layer, index)
            # The cup keeps the block's heading relative to the tool: the tool turns by what the block must.
            place_yaw = slot_yaw - feeder_yaw + HEADINGS
            q_place = inverse_kinematics(np.broadcast_to(position, (len(HEADINGS), 3)), yaw=place_yaw, spec=spec)
            cycle = leg(here, q_pick) + leg(q_pick, q_place)
            best = int(np.argmin(cycle))
            costs.append(float(cycle[best]))
            here = np.broadcast_to(q_place[best], (len(HEADINGS), 5))
    return costs


def cycle_bounds(spec: ArmSpec, layout: TowerLayout, feeder: FeederConfig) -> list[float]:
    """The lower bound (s) of each block's cycle, in build order (layer by layer, slot by slot)."""
    v_max = np.asarray(spec.velocity_limits)
    return _cheapest_cycles(spec, layout, feeder, lambda a, b: leg_time(a, b, v_max, MAX_ACCELERATION))


def cartesian_cycle_steps(spec: ArmSpec, layout: TowerLayout, feeder: FeederConfig) -> np.ndarray:
    """The cartesian action mode's floor of control steps of each block's cycle, in build order: each leg
    (the last release point, or home, to the pick point; the pick point to the slot) a straight line at the
    action limit (its Chebyshev distance over the per-step scales, the tool's turn included), and never
    shorter than the servo-limited leg of :func:`cycle_bounds`; plus a step each to grasp and to release."""
    scale = ACTION_SCALES["cartesian"]
    v_max = np.asarray(spec.velocity_limits)

    def action_steps(q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        (p_from, yaw_from), (p_to, yaw_to) = (_tool_pose(q, spec) for q in (q_from, q_to))
        turn = np.abs((yaw_to - yaw_from + np.pi) % (2 * np.pi) - np.pi)
        chebyshev = np.maximum(np.max(np.abs(p_to - p_from) / scale[:3], axis=-1), turn / scale[3])
        servo = leg_time(q_from, q_to, v_max, MAX_ACCELERATION) * CONTROL_HZ
        return np.ceil(np.maximum(chebyshev, servo))

    return np.asarray(_cheapest_cycles(spec, layout, feeder, action_steps)) + 2


def _tool_pose(q: np.ndarray, spec: ArmSpec) -> tuple[np.ndarray, np.ndarray]:
    """Tool positions (..., 3) (m) and headings (...,) (rad) of joint configurations (..., 5)."""
    frames = forward_kinematics(q, spec=spec)
    return frames[..., :3, 3], np.arctan2(frames[..., 1, 0], frames[..., 0, 0])


def expert_pace(blocks: int, seed: int) -> tuple[int, int, dict[str, tuple[int, int]]]:
    """The scripted expert building ``blocks`` blocks from layer 0 (cartesian): (control steps, blocks placed,
    {phase: (steps, steps with a motion entry of the action at +-1)})."""
    import gymnasium as gym

    import jenga_gym  # noqa: F401  (registers the environment)
    from agents.scripted import ScriptedExpert

    env = gym.make("JengaTower-v0", blocks_per_episode=blocks, start_layers=0, start_held=0.0)
    try:
        expert = ScriptedExpert.for_env(env)
        obs, info = env.reset(seed=seed)
        steps, done, phases = 0, False, {}
        while not done:
            action = expert.predict(obs)[0]
            seen = phases.setdefault(expert.phases[0].value, [0, 0])
            seen[0] += 1
            seen[1] += int(np.max(np.abs(action[:-1])) >= 0.999)
            obs, _, terminated, truncated, info = env.step(action)
            steps, done = steps + 1, terminated or truncated
        return steps, int(info["blocks_placed"]), {k: (v[0], v[1]) for k, v in phases.items()}
    finally:
        env.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=54, help="blocks the expert builds from layer 0 (1..54)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the expert's episode")
    args = parser.parse_args(argv)
    if not 1 <= args.blocks <= 54:
        parser.error(f"--blocks must be in [1, 54], got {args.blocks}")
    print(common.machine_info())
    bounds = np.asarray(cycle_bounds(ArmSpec(), TowerLayout(), FeederConfig()))
    steps_bound = np.ceil(bounds * CONTROL_HZ) + 2  # + a step to grasp and one to release
    print(f"servo-limited floor per block (54 slots, joint speeds {ArmSpec().velocity_limits} rad/s, "
          f"{MAX_ACCELERATION} rad/s^2):")
    print(f"  {bounds.mean():.2f} s on average ({bounds.min():.2f}-{bounds.max():.2f} s), "
          f"{steps_bound.mean():.1f} control steps at {CONTROL_HZ:.0f} Hz ({steps_bound.min():.0f}-"
          f"{steps_bound.max():.0f}); the whole tower {steps_bound.sum():.0f} steps")
    cartesian = cartesian_cycle_steps(ArmSpec(), TowerLayout(), FeederConfig())
    print(f"cartesian action mode's floor per block (at most {ACTION_SCALES['cartesian'][0] * 1000:.0f} mm per axis "
          f"and {ACTION_SCALES['cartesian'][3]} rad per step, straight legs): {cartesian.mean():.1f} control steps "
          f"on average ({cartesian.min():.0f}-{cartesian.max():.0f}); the whole tower {cartesian.sum():.0f} steps")
    first = int(args.blocks)
    steps, placed, phases = expert_pace(first, args.seed)
    floor = steps_bound[:first].sum()
    print(f"scripted expert, {first} blocks from layer 0 (seed {args.seed}): {steps} steps for {placed} placed, "
          f"{steps / max(placed, 1):.1f} per block; {steps / floor:.2f}x the servo floor of those blocks "
          f"({floor:.0f}), "
          f"{steps / cartesian[:first].sum():.2f}x the cartesian one ({cartesian[:first].sum():.0f})")
    print("  its steps per block by phase (share with an action entry at the limit):")
    for name, (n, at_limit) in sorted(phases.items(), key=lambda item: -item[1][0]):
        print(f"    {name:12s} {n / max(placed, 1):6.1f}  ({at_limit / n:.0%})")
    print(f"  a policy 25% faster than the expert: {0.75 * steps / max(placed, 1):.1f} steps per block; half: "
          f"{0.5 * steps / max(placed, 1):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
