"""Residual SAC (or PPO) on the frozen cartesian clone (README.md here): does online RL learn a faster build?

Writes ``log.jsonl`` (training returns every 10 episodes, and the periodic evaluations) and a checkpoint of
the residual at each evaluation into ``--out``. Run from the checkout:
``python results/experiments/residual_sac/run.py --out out/residual_r1 --gate speed``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import BaseCallback

import jenga_gym  # noqa: F401  (registers the environment)
from agents.features import JengaFeatures
from agents.finetune import DemoAnchor, HoldPolicy
from agents.policies import load_model
from agents.residual import GATES, ResidualPolicy, ResidualSettings, residual_env, save_residual, zero_residual_actor
from agents.rollout import run_episode
from agents.shaping import PaceShaping

EVAL_SEED = 50_000  # the evaluation episodes' seeds: no training episode uses them


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="models/bc_sac_JengaTower-v0.zip", help="the frozen base model")
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=40_000, help="online env steps")
    parser.add_argument("--scale", type=float, default=0.5, help="the residual's bound (fraction of the action)")
    parser.add_argument("--gate", choices=GATES, default="none", help="where the residual acts (agents.residual)")
    parser.add_argument("--cost", type=float, default=0.0, help="reward lost per squared change to the base's motion")
    parser.add_argument("--shaping", action="store_true", help="train on the pace-shaped reward (agents.shaping)")
    parser.add_argument("--gamma", type=float, default=0.99)
    parser.add_argument("--lr", type=float, default=3e-4)
    parser.add_argument("--log-std", type=float, default=-1.0, help="the actor's initial log-std")
    parser.add_argument("--hold", type=int, default=5_000, help="steps the actor is held at zero")
    parser.add_argument("--blocks", type=int, default=3, help="blocks per training episode")
    parser.add_argument("--algo", choices=("sac", "ppo"), default="sac",
                        help="ppo: on-policy, its advantages from a learned time-to-go (a state value)")
    parser.add_argument("--fail-penalty", type=float, default=0.0, help="reward lost by an episode ending unplaced")
    parser.add_argument("--block-episodes", action="store_true",
                        help="each placed block ends the learner's episode; the build goes on (agents.block_episodes)")
    parser.add_argument("--end-when-disturbed", type=int, default=0,
                        help="training env: end an episode once the tower stays disturbed this many steps")
    parser.add_argument("--n-steps", type=int, default=2048, help="ppo: env steps per update")
    parser.add_argument("--resume", type=Path, help="ppo: a checkpoint of this run to go on from (to --steps in all)")
    parser.add_argument("--eval-blocks", type=int, default=3, help="blocks per evaluation episode")
    parser.add_argument("--eval-every", type=int, default=5_000)
    parser.add_argument("--eval-episodes", type=int, default=10)
    args = parser.parse_args()
    if args.resume and args.algo != "ppo":
        parser.error(f"--resume goes on from a PPO checkpoint; --algo is {args.algo!r}")
    torch.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    log = (args.out / "log.jsonl").open("a")

    def write(record: dict) -> None:
        print(json.dumps(record), flush=True)
        log.write(json.dumps(record) + "\n")
        log.flush()

    env_kwargs = dict(action_mode="cartesian", blocks_per_episode=args.blocks, start_layers="random",
                      reward_type="sparse")
    base = load_model(args.base)
    env = gym.make("JengaTower-v0", **env_kwargs, end_when_disturbed=args.end_when_disturbed)
    if args.shaping:
        env = PaceShaping(env, args.gamma)
    env = residual_env(env, base, ResidualSettings(base=args.base, scale=args.scale, gate=args.gate, cost=args.cost,
                                                   fail_penalty=args.fail_penalty, block_episodes=args.block_episodes))
    if args.algo == "sac":
        model = SAC("MultiInputPolicy", env, gamma=args.gamma, learning_rate=args.lr, buffer_size=300_000,
                    batch_size=256, learning_starts=0, seed=args.seed, device="cpu",
                    policy_kwargs=dict(net_arch=[256, 256], features_extractor_class=JengaFeatures))
        zero_residual_actor(model, args.log_std)
        hold = DemoAnchor(None, hold_steps=args.hold, bc_steps=0)
    elif args.resume:  # its weights and optimizer state; the rollout buffer starts empty
        model = PPO.load(args.resume, env=env, device="cpu")
        hold = HoldPolicy(args.hold)
    else:
        model = PPO("MultiInputPolicy", env, gamma=args.gamma, learning_rate=args.lr, n_steps=args.n_steps,
                    batch_size=256, n_epochs=10, clip_range=0.1, target_kl=0.02, ent_coef=0.0, seed=args.seed,
                    device="cpu", policy_kwargs=dict(net_arch=[256, 256], features_extractor_class=JengaFeatures,
                                                     log_std_init=args.log_std))
        zero_residual_actor(model, args.log_std)  # the first actions are the clone's, plus noise
        hold = HoldPolicy(args.hold)
    eval_env = gym.make("JengaTower-v0", **{**env_kwargs, "blocks_per_episode": args.eval_blocks})

    def evaluate(step: int) -> None:
        policy = ResidualPolicy(base, model, args.scale, args.gate)
        start = time.perf_counter()
        results = [run_episode(policy, eval_env, EVAL_SEED + i, {"start_layers": (i * 5) % 16})
                   for i in range(args.eval_episodes)]
        complete = [r for r in results if r.success]
        write({"step": step, "success": len(complete) / len(results), "blocks": sum(r.blocks_placed for r in results),
               "steps_per_block_success": float(np.mean([r.steps / r.blocks_to_place for r in complete]))
               if complete else None, "wall": round(time.perf_counter() - start, 1)})

    class Progress(BaseCallback):
        def __init__(self):
            super().__init__()
            self.episode_return, self.returns, self.start = 0.0, [], time.perf_counter()
            self.episode_steps, self.steps = 0, []

        def _on_step(self) -> bool:
            self.episode_return += float(self.locals["rewards"][0])
            self.episode_steps += 1
            if self.locals["dones"][0]:
                self.returns.append(self.episode_return)
                self.steps.append(self.episode_steps)
                self.episode_return, self.episode_steps = 0.0, 0
                if len(self.returns) % 10 == 0:
                    write({"train_step": self.num_timesteps, "mean_return_10": float(np.mean(self.returns[-10:])),
                           "mean_steps_10": float(np.mean(self.steps[-10:])),
                           "ent_coef": float(torch.exp(self.model.log_ent_coef.detach()))
                           if hasattr(self.model, "log_ent_coef") else None,
                           "sps": round(self.num_timesteps / (time.perf_counter() - self.start), 1)})
            if self.num_timesteps % args.eval_every == 0:
                evaluate(self.num_timesteps)
                save(f"residual_{self.num_timesteps}")
            return True

    def save(name: str) -> None:
        save_residual(model, args.out / name, args.base, args.scale, args.gate)

    if not args.resume:
        evaluate(0)
    model.learn(args.steps - model.num_timesteps, callback=[hold, Progress()], reset_num_timesteps=not args.resume)
    save("residual_final")


if __name__ == "__main__":
    main()
