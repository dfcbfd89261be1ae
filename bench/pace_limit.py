"""How fast can this arm build the tower at all? The floor of control steps per block
(:func:`jenga_gym.pace.pace_limit`: the servos' speed and acceleration limits, and each action mode's bound on
the motion per step), beside the scripted expert's measured pace.

The expert's pace is measured in the same run: the scripted expert building ``--blocks`` blocks in cartesian
mode (default a whole tower from layer 0), with its steps per block in each of its phases (``Phase``) and
the share of them at the action limit.

Run: ``python bench/pace_limit.py [--blocks 54] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import sys

import common  # also puts the checkout on sys.path
import numpy as np

from jenga_gym.envs.controllers import ACTION_SCALES
from jenga_gym.kinematics import ArmSpec
from jenga_gym.pace import pace_limit
from jenga_gym.sim.arm import SERVO_ACCELERATION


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
    floors = {mode: pace_limit(action_mode=mode) for mode in (None, "cartesian", "joint")}
    for mode, what in ((None, f"the servos alone (joint speeds {ArmSpec().velocity_limits} rad/s, "
                              f"{SERVO_ACCELERATION} rad/s^2)"),
                       ("cartesian", f"cartesian actions (at most {ACTION_SCALES['cartesian'][0] * 1000:.0f} mm per "
                                     f"axis and {ACTION_SCALES['cartesian'][3]} rad per step)"),
                       ("joint", f"joint actions (at most {ACTION_SCALES['joint'][0]} rad per joint per step)")):
        cycles = np.asarray(floors[mode].cycle_steps)
        print(f"floor per block, {what}: {cycles.mean():.1f} control steps on average ({cycles.min()}-{cycles.max()}, "
              f"{floors[mode].seconds_per_block:.2f} s); the whole tower {cycles.sum()} steps")
    servo, cartesian = np.asarray(floors[None].cycle_steps), np.asarray(floors["cartesian"].cycle_steps)
    first = int(args.blocks)
    steps, placed, phases = expert_pace(first, args.seed)
    floor = servo[:first].sum()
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
