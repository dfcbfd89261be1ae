"""A k-times longer physics step while the held block is in free air: issue 18's allowed shortcut, tried.

The scene's step is replaced from the outside (nothing in the package is edited): when the held block
is clear of every other body by the scene's free-air margin, the control step runs ``substeps / k``
physics steps of ``k * time_step`` (PyBullet's fixedTimeStep set for that control step and put back
after it), optionally with the servos' position gain times k. Measured on the scripted expert's
single-block episodes (``start_layers="random"``, seeds 0..N-1):

1. open loop: the expert's actions of a ``"fast"`` episode replayed with the long step; the tool's
   position after each control step against the ``"fast"`` episode's, over the first carry (from the
   first free-air step to the first step after it that is not);
2. the same open-loop replay with a uniform 1/240 s step (``PhysicsConfig(time_step=1/240)``) against
   1/480 s, over the first 40 steps (the reach to the feeder, no block held): the servo alone;
3. closed loop: env.step rate and successes of ``"fast"`` and of the long step, k = 2 and 4.

Run from the repository root: ``python results/experiments/free_air_long_step/run.py [N]``.
"""

from __future__ import annotations

import sys
import time

import gymnasium as gym
import numpy as np
import pybullet as p

import jenga_gym  # noqa: F401  (registers JengaTower-v0)
from agents.scripted import ScriptedExpert
from jenga_gym.sim import scene

SETTING = {"k": 1, "gain": False}  # the long step's factor, and whether the servo gain scales with it


def long_step(self: scene.JengaScene, q_goal: np.ndarray, suction_on: bool) -> None:
    """JengaScene.step of the "fast" preset (a release wakes the whole tower), with the long free-air step."""
    self.arm.set_goal(q_goal)
    if self.suction.set(suction_on):
        self._wake_tower()
    cfg, client = self.physics, self.world.client
    self._choose_solver_iterations()
    held = self.suction.held
    free = held is not None and not self.world.bodies_near(self.blocks.bodies[held], scene._FREE_AIR_MARGIN,
                                                           ignore=(self.arm.body,))
    k = SETTING["k"] if free else 1
    dt = cfg.time_step * k
    gains = self.arm._gains
    if k > 1:
        p.setPhysicsEngineParameter(fixedTimeStep=dt, physicsClientId=client)
        if SETTING["gain"]:
            self.arm._gains = [g * k for g in gains]
    for setpoint in self.arm.plan_substeps(cfg.substeps // k, dt):
        self.arm.command(setpoint)
        p.stepSimulation(physicsClientId=client)
        self.world.sim_time += dt
        if self.suction.on and self.suction.held is None:
            touched = self.suction.touched_block()
            if touched is not None:
                if touched in self.blocks.frozen:
                    self._wake_tower()
                self.suction.attach(touched)
    if k > 1:
        p.setPhysicsEngineParameter(fixedTimeStep=cfg.time_step, physicsClientId=client)
        self.arm._gains = gains
    self.free_air = free
    if self.settling and self.all_at_rest():
        self.settling = False
        self._freeze_settled()
        self._sleep_resting()


scene.JengaScene.step = long_step


def episode(seed: int, k: int = 1, gain: bool = False, physics="fast", actions=None, limit=None, start_layers="random"):
    """:return: actions, tool positions (m) and free-air flags per control step, success, env.step seconds"""
    SETTING.update(k=k, gain=gain)
    env = gym.make("JengaTower-v0", physics=physics, start_layers=start_layers)
    obs, _ = env.reset(seed=seed)
    expert = ScriptedExpert.for_env(env)
    acts, path, free, seconds, info = [], [], [], 0.0, {}
    while len(acts) < (limit or len(actions or []) or 10**6):
        a = actions[len(acts)] if actions is not None else expert.predict(obs)[0]
        t = time.perf_counter()
        obs, _, terminated, truncated, info = env.step(a)
        seconds += time.perf_counter() - t
        acts.append(a)
        path.append(env.unwrapped._state.tool_position.copy())
        free.append(env.unwrapped.scene.free_air)
        if terminated or truncated:
            break
    env.close()
    return acts, np.array(path), np.array(free), bool(info.get("is_success")), seconds


def main(n: int) -> None:
    print("1. open loop, the first carry: tool position, max over the carry's steps, against k = 1 (mm)")
    for seed in range(n):
        acts, ref, free, _, _ = episode(seed)
        f0 = int(np.argmax(free))
        f1 = f0 + int(np.argmax(~free[f0:]))
        row = [f"  seed {seed}: carry steps {f0}..{f1}"]
        for k, gain in ((2, False), (2, True), (4, False), (4, True)):
            _, path, _, _, _ = episode(seed, k, gain, actions=acts[:f1 + 1])
            deviation = 1000 * np.linalg.norm(path - ref[:f1 + 1], axis=1)[f0:].max()
            row.append(f"k{k}{' gain x k' if gain else ''} {deviation:.3f}")
        print(", ".join(row), flush=True)

    print("2. open loop, a uniform 1/240 s step against 1/480 s, the first 40 steps (reach to the feeder)")
    for seed in range(min(n, 3)):
        acts, ref, _, _, _ = episode(seed, physics={"time_step": 1 / 480}, limit=40, start_layers=0)
        _, path, _, _, _ = episode(seed, physics={"time_step": 1 / 240}, actions=acts, start_layers=0)
        speed = 1000 * np.linalg.norm(np.diff(ref, axis=0), axis=1).max()
        print(f"  seed {seed}: max {1000 * np.linalg.norm(path - ref, axis=1).max():.3f} mm (tool up to {speed:.1f} mm "
              "per control step)", flush=True)

    print("3. closed loop, the expert: env.step rate (rounds alternate) and successes")
    rates: dict[int, list[float]] = {1: [], 2: [], 4: []}
    successes = dict.fromkeys(rates, 0)
    for _ in range(2):
        for k in rates:
            steps = seconds = 0.0
            for seed in range(n):
                acts, _, _, ok, s = episode(seed, k)
                steps, seconds = steps + len(acts), seconds + s
                successes[k] += ok
            rates[k].append(steps / seconds)
    for k, r in rates.items():
        print(f"  k {k}: {np.median(r):.0f} env.step/s ({np.median(r) / np.median(rates[1]):.2f}x k = 1), "
              f"{successes[k]}/{2 * n} placed")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 6)
