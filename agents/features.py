"""A fixed feature map of ``JengaTower-v0`` observations for the learned policies.

Placing a block takes millimetre decisions (let go 1 mm above the support, within a few mm of
the slot) in a workspace half a metre across. Fed raw metres, or standardised over whole
episodes, those millimetres are a few thousandths of an input's range, and a network fits them
poorly. This extractor gives every field a fixed physical scale and adds *fine* channels:
the relative vectors that decide the last centimetres, squashed with ``tanh(x / scale)`` so a
millimetre is a sizeable input near the goal while far away the channel saturates. It has no
state to fit, so a saved model needs nothing beside its zip.
"""

from __future__ import annotations

import gymnasium as gym
import torch as th
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

from jenga_gym import ENV_ID
from jenga_gym.envs.jenga_tower import OBS_SIZE, OBSERVATION_LAYOUT, OBSERVATION_SLICES

__all__ = ["JengaFeatures", "COARSE_SCALES", "FINE_SCALES"]

# Divisors that bring each observation field to about [-1, 1] over the workspace.
COARSE_SCALES: dict[str, float] = {
    "joint_angles": 3.0, "joint_velocities": 3.0, "joint_goal": 3.0,
    "tool_position": 0.3, "tool_yaw_cos_sin": 1.0,
    "target_tool_position": 0.3, "target_tool_yaw_cos_sin": 1.0,
    "suction_on_held": 1.0,
    "block_position": 0.3, "block_yaw_cos_sin_2": 1.0, "block_up_z": 1.0, "block_velocity": 0.3,
    "block_minus_tool": 0.3, "block_yaw_in_tool_cos_sin_2": 1.0,
    "slot_position": 0.3, "slot_yaw_cos_sin_2": 1.0, "slot_minus_block": 0.3,
    "tower_top": 0.01,  # offsets of the blocks from their slots; the filled flags stay 0/1
}
# Fine channels: (name, scale (m)) of tanh(vector / scale).
FINE_SCALES: tuple[tuple[str, float], ...] = (
    ("slot_minus_block", 0.01),
    ("slot_minus_block", 0.002),
    ("block_minus_tool", 0.01),
    ("tool_lag", 0.01),  # commanded minus measured tool position
    ("goal_minus_achieved", 0.01),
    ("goal_minus_achieved", 0.002),
)


class JengaFeatures(BaseFeaturesExtractor):
    """Scaled observation, scaled goals, fine relative vectors and heading errors.

    Heading errors are sines of doubled angle differences (the block is half-turn symmetric),
    so they are small and signed near alignment.

    :param observation_space: the environment's ``Dict`` observation space
    """

    def __init__(self, observation_space: gym.spaces.Dict):
        self._slices = OBSERVATION_SLICES
        n_obs = OBS_SIZE
        if observation_space["observation"].shape != (n_obs,):
            raise ValueError(f"JengaFeatures needs a {ENV_ID} observation of size {n_obs}, "
                             f"got {observation_space['observation'].shape}")
        n_goal = observation_space["desired_goal"].shape[0]
        super().__init__(observation_space, features_dim=n_obs + 2 * n_goal + 3 * len(FINE_SCALES) + 3)
        scale = th.ones(n_obs)
        for name, _ in OBSERVATION_LAYOUT:
            scale[self._slices[name]] = COARSE_SCALES[name]
        tower_top = self._slices["tower_top"]
        scale[tower_top.start:tower_top.stop:4] = 1.0  # the slots' filled flags
        self.register_buffer("obs_scale", scale)
        goal_scale = th.tensor([0.3, 0.3, 0.3] + [1.0] * (n_goal - 3))
        self.register_buffer("goal_scale", goal_scale)
        # Derived constants for the one-pass forward (not saved: a model's zip keeps only the two above).
        self.register_buffer("input_scale", th.cat([scale, goal_scale, goal_scale]), persistent=False)
        self.register_buffer("fine_scale", th.tensor([s for _, s in FINE_SCALES for _ in range(3)]),
                             persistent=False)
        # The three heading pairs, as (cos, sin) indices into [observation, achieved, desired]:
        # sin(a - b) = a_sin b_cos - a_cos b_sin.
        sl, desired = self._slices, n_obs + n_goal
        pairs = ((sl["slot_yaw_cos_sin_2"].start, sl["block_yaw_cos_sin_2"].start),
                 (desired + 3, n_obs + 3),
                 (sl["target_tool_yaw_cos_sin"].start, sl["tool_yaw_cos_sin"].start))
        for name, index in (("heading_a_cos", [a for a, _ in pairs]), ("heading_b_cos", [b for _, b in pairs])):
            self.register_buffer(name, th.tensor(index), persistent=False)

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        obs = observations["observation"]
        achieved, desired = observations["achieved_goal"], observations["desired_goal"]
        sl = self._slices
        smb, bmt = obs[..., sl["slot_minus_block"]], obs[..., sl["block_minus_tool"]]
        lag = obs[..., sl["target_tool_position"]] - obs[..., sl["tool_position"]]
        goal = desired[..., :3] - achieved[..., :3]
        # FINE_SCALES' vectors side by side, squashed in one call.
        fine = th.tanh(th.cat([smb, smb, bmt, lag, goal, goal], dim=-1) / self.fine_scale)
        inputs = th.cat([obs, achieved, desired], dim=-1)
        a_cos, b_cos = self.heading_a_cos, self.heading_b_cos
        headings = (inputs[..., a_cos + 1] * inputs[..., b_cos] - inputs[..., a_cos] * inputs[..., b_cos + 1])
        return th.cat([inputs / self.input_scale, fine, headings], dim=-1)
