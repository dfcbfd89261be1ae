"""Where the shipped pixel policy's episodes end on a low and a middle layer: the block held or placed, and
its offset from the slot (the env's info). Run from the repository's root:

    python results/sweeps/sac_pixels_dagger/end_states.py
"""

import gymnasium as gym
import yaml

import jenga_gym  # noqa: F401
from agents.policies import load_policy

hyperparams = yaml.safe_load(open("hyperparams/sac_pixels.yml"))["JengaTower-v0"]
env = gym.make("JengaTower-v0", **hyperparams["env_kwargs"])
model = load_policy("models/bc_dagger4_sac_pixels_JengaTower-v0.zip", env)
for seed, layer in ((10000, 0), (10001, 1), (10004, 4)):  # episodes 0, 1 and 4 of the 200-block evaluation
    obs, info = env.reset(seed=seed, options={"start_layers": layer})
    picked = None
    for step in range(1, 201):
        obs, _, terminated, truncated, info = env.step(model.predict(obs, deterministic=True)[0])
        if info["block_held"] and picked is None:
            picked = step
        if terminated or truncated:
            break
    print(f"seed {seed}, layer {layer}: {step} steps, placed {info['blocks_placed']}, picked at step {picked}, "
          f"held at the end {info['block_held']}, x-y {1000 * info['block_xy_error']:.1f} mm, "
          f"z {1000 * info['block_z_error']:.1f} mm off the slot")
env.close()
