"""Benchmark: the env's step with camera observations, against the state-only env and panda-gym rendering.

``python bench/camera_speed.py [--steps N] [--repeat R] [--seed S] [--size PX] [--skip-panda]``

Measured in one run, in rounds whose order rotates (as ``bench/env_speed.py`` does, whose ``Config`` this
reuses), rates the median over R rounds of N steps, episodes resetting as they end:

1. ``JengaTower-v0`` single block, the scripted expert acting, ``obs_mode="state"``;
2. the same with ``obs_mode="state+rgbd"`` and one camera, the scene's, PX x PX RGB-D (the expert reads
   the state half; a pixel policy's ``"rgbd"`` renders the same images);
3. the same with the scene and the wrist camera;
4. ``PandaPickAndPlace-v3`` (random actions) with ``render_width = render_height = PX`` and a frame
   rendered every step (Gymnasium's ``AddRenderObservation``): what panda-gym's users do for pixels;
5. ``PandaPickAndPlace-v3`` without rendering, for scale.

"x panda" is a rate over the rendering panda's in the same round (median over rounds). The issue's aim:
>= 300 steps/s for row 2 on this machine, and >= 1x panda's rendered step.
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import asdict

from common import machine_info, quiet_stdout  # also puts the checkout on sys.path
from env_speed import Config, rotated

with quiet_stdout():
    import gymnasium as gym
    from gymnasium.wrappers import AddRenderObservation

    import jenga_gym
    from jenga_gym.sim.camera import SCENE_CAMERA, WRIST_CAMERA

    try:
        import panda_gym  # noqa: F401  (registers the Panda envs)
    except ImportError:
        panda_gym = None

PACKAGES = ("numpy", "pybullet", "gymnasium", "panda-gym")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1000, help="env steps per measurement (default 1000)")
    ap.add_argument("--repeat", type=int, default=3, help="rounds; rates are medians over them (default 3)")
    ap.add_argument("--seed", type=int, default=0, help="reset / action-space seed (default 0)")
    ap.add_argument("--size", type=int, default=84, help="image width and height (px; default 84)")
    ap.add_argument("--skip-panda", action="store_true", help="leave out the panda-gym baselines")
    args = ap.parse_args(argv)
    if min(args.steps, args.repeat) < 1 or not 8 <= args.size <= 1024:
        ap.error(f"--steps and --repeat must be >= 1 and --size in [8, 1024], got {args.steps}, {args.repeat}, "
                 f"{args.size}")
    t_start = time.perf_counter()
    print(machine_info(PACKAGES))
    px = {"width": args.size, "height": args.size}
    scene, wrist = ({**asdict(SCENE_CAMERA), **px}, {**asdict(WRIST_CAMERA), **px})

    def jenga(**kwargs):
        return lambda: gym.make(jenga_gym.ENV_ID, start_layers="random", camera_renderer="tiny", **kwargs)

    configs = [
        Config("Jenga state, expert", jenga(), "expert", args.seed, "cartesian"),
        Config(f"Jenga state+rgbd scene {args.size}px, expert", jenga(obs_mode="state+rgbd", cameras=[scene]),
               "expert", args.seed, "cartesian"),
        Config(f"Jenga state+rgbd scene+wrist {args.size}px, expert",
               jenga(obs_mode="state+rgbd", cameras=[scene, wrist]), "expert", args.seed, "cartesian"),
    ]
    use_panda = panda_gym is not None and not args.skip_panda
    if panda_gym is None and not args.skip_panda:
        print("panda_gym not importable (pip install -e '.[bench]'): no baseline")
    panda_rendered = None
    if use_panda:
        panda_rendered = Config(f"Panda PickAndPlace rgb {args.size}px, random", lambda: AddRenderObservation(
            gym.make("PandaPickAndPlace-v3", render_mode="rgb_array", render_width=args.size,
                     render_height=args.size), render_only=False), "random", args.seed)
        configs += [panda_rendered, Config("Panda PickAndPlace state, random",
                                           lambda: gym.make("PandaPickAndPlace-v3"), "random", args.seed)]
    for c in configs:  # warm-up: caches, first-call costs
        c.measure(min(100, args.steps), 10_000, record=False)
    print(f"{args.steps} steps per measurement, {args.repeat} rounds, seed {args.seed}, order rotated each round")
    ratios: dict[str, list[float]] = {c.label: [] for c in configs}
    for r in range(args.repeat):
        for c in rotated(configs, r):
            c.measure(args.steps, r)
        if panda_rendered is not None:
            for c in configs:
                ratios[c.label].append(c.rates[-1] / panda_rendered.rates[-1])
    med = statistics.median
    print(f"{'configuration':<44} {'steps/s':>8} {'step alone':>10} {'x panda rgb':>11}")
    for c in configs:
        x = f"{med(ratios[c.label]):>11.2f}" if ratios[c.label] else f"{'-':>11}"
        print(f"{c.label:<44} {med(c.rates):>8.0f} {med(c.step_rates):>10.0f} {x}")
    one_camera = configs[1]
    verdict = "met" if med(one_camera.rates) >= 300 else "not met"
    line = f"aim >= 300 steps/s with one {args.size}px RGB-D camera: {med(one_camera.rates):.0f} ({verdict})"
    if ratios[one_camera.label]:
        line += f"; {med(ratios[one_camera.label]):.2f}x panda-gym's rendered step (aim >= 1x)"
    print(line)
    print(f"took {time.perf_counter() - t_start:.0f} s")
    for c in configs:
        c.env.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
