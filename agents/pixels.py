"""The feature map of a camera policy: keypoints from each camera, the arm's proprioception, the goal.

In an image-only ``obs_mode`` the policy sees the arm and the goal (the slot to fill), not the block: where the
block lies at the feeder (+-10 mm, +-15 deg) and where it sits in the cup must come from the images, to within
the 5 mm and 5 deg a placement allows. SB3's ``CombinedExtractor`` (a NatureCNN of 512 features per image, the
vectors, ``achieved_goal`` included, in raw metres beside them) cloned 2% of single blocks here from 200
demonstrations. This one is built
for locating things in an image from few demonstrations:

- each camera's RGB and depth are stacked (4 channels) into one small CNN whose last layer is read by a
  spatial softmax: the expected (x, y) of each channel's activation, a keypoint, sub-pixel and cheap
  (Levine et al. 2016, "End-to-end training of deep visuomotor policies"; robomimic's image policies);
- while training, each image can be shifted at random by up to ``shift`` pixels (DrQ's augmentation), which
  fights memorising a few hundred demonstrations but blurs where the block is (off by default);
- an *auxiliary head* reads the keypoints and the proprioception and estimates where the block is
  (:func:`auxiliary_targets`: the block relative to the tool, its heading in the cup, its pose, the slot
  relative to it). Behaviour cloning fits it to the simulator's state, which the demonstrations were
  recorded with (:class:`agents.cloning.BehaviourCloning`); the estimate is also part of the features. At
  run time the policy reads nothing but the images, the proprioception and the goal.

Proprioception and goal are scaled as :class:`agents.features.JengaFeatures` scales them, with the goal
relative to the tool as a fine channel. ``achieved_goal`` (the block's pose) is not read.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from agents.features import COARSE_SCALES
from jenga_gym.envs.observation import OBS_SIZE, OBSERVATION_SLICES, PROPRIOCEPTION_FIELDS, PROPRIOCEPTION_SIZE

__all__ = ["PixelFeatures", "auxiliary_targets", "AUXILIARY_FIELDS"]

# What the auxiliary head estimates: (field of the state observation, how it is brought to about [-1, 1]):
# a number divides, ("tanh", s) is tanh(x / s), fine near zero (m).
AUXILIARY_FIELDS: tuple[tuple[str, float | tuple[str, float]], ...] = (
    ("block_minus_tool", ("tanh", 0.02)),
    ("block_yaw_in_tool_cos_sin_2", 1.0),
    ("block_position", 0.3),
    ("block_yaw_cos_sin_2", 1.0),
    ("block_up_z", 1.0),
    ("slot_minus_block", ("tanh", 0.02)),
)
AUXILIARY_SIZE = sum(OBSERVATION_SLICES[name].stop - OBSERVATION_SLICES[name].start for name, _ in AUXILIARY_FIELDS)
_GOAL_FINE_SCALE = 0.02  # m: tanh((goal - tool) / this), the last centimetres of a placement


def auxiliary_targets(state: np.ndarray) -> np.ndarray:
    """The auxiliary head's targets for full state observations ``state`` (..., 73): :data:`AUXILIARY_FIELDS`,
    scaled, side by side (float32)."""
    state = np.asarray(state, dtype=np.float32)
    if state.shape[-1] != OBS_SIZE:
        raise ValueError(f"auxiliary targets need the full state observation ({OBS_SIZE} values; record with "
                         f"obs_mode 'state+rgbd'), got {state.shape[-1]} values")
    parts = []
    for name, scale in AUXILIARY_FIELDS:
        value = state[..., OBSERVATION_SLICES[name]]
        parts.append(np.tanh(value / scale[1]) if isinstance(scale, tuple) else value / scale)
    return np.concatenate(parts, axis=-1).astype(np.float32)


class SpatialSoftmax(nn.Module):
    """(B, C, H, W) activations to (B, 2C): the expected image coordinates, in [-1, 1], of each channel."""

    def __init__(self, height: int, width: int):
        super().__init__()
        ys, xs = th.meshgrid(th.linspace(-1, 1, height), th.linspace(-1, 1, width), indexing="ij")
        self.register_buffer("grid", th.stack([xs.reshape(-1), ys.reshape(-1)], dim=1), persistent=False)

    def forward(self, x: th.Tensor) -> th.Tensor:
        weights = th.softmax(x.flatten(2), dim=-1)  # (B, C, H W)
        return (weights @ self.grid).flatten(1)  # (B, C, 2) -> (B, 2C)


def _random_shift(images: th.Tensor, shift: int) -> th.Tensor:
    """Each image of the batch moved by up to ``shift`` pixels each way, its border repeated (DrQ)."""
    n, _, h, w = images.shape
    padded = nn.functional.pad(images, (shift, shift, shift, shift), mode="replicate")
    dx = th.randint(0, 2 * shift + 1, (n,), device=images.device)
    dy = th.randint(0, 2 * shift + 1, (n,), device=images.device)
    rows = (dy[:, None] + th.arange(h, device=images.device)[None])  # (n, h)
    cols = (dx[:, None] + th.arange(w, device=images.device)[None])  # (n, w)
    batch = th.arange(n, device=images.device)[:, None, None]
    out = padded.permute(0, 2, 3, 1)[batch, rows[:, :, None], cols[:, None, :]]  # (n, h, w, C)
    return out.permute(0, 3, 1, 2)


class PixelFeatures(BaseFeaturesExtractor):
    """Keypoints of every camera, scaled proprioception and goal, and the auxiliary estimate of the block.

    For the image-only ``obs_mode``s (``"rgb"``, ``"depth"``, ``"rgbd"``) of ``JengaTower-v0``; images
    arrive scaled to [0, 1] (SB3 normalises uint8 image spaces).

    :param observation_space: the environment's ``Dict`` observation space
    :param keypoints: channels of each camera's last convolution, each read as one keypoint
    :param shift: the largest random shift of an image while training (pixels); 0, the default, for none: the
        wrist camera is fixed to the tool, so a pixel of shift there is 2 mm of the block's place in the cup
    :param auxiliary_weight: the auxiliary head's loss against the action's in behaviour cloning
    """

    def __init__(self, observation_space: gym.spaces.Dict, keypoints: int = 32, shift: int = 0,
                 auxiliary_weight: float = 1.0):
        cameras = sorted({key.rsplit("_", 1)[0] for key in observation_space.spaces
                          if key.endswith(("_rgb", "_depth"))})
        if not cameras:
            raise ValueError(f"PixelFeatures needs camera images in the observation, it has {list(observation_space)}")
        if observation_space["observation"].shape != (PROPRIOCEPTION_SIZE,):
            raise ValueError(f"PixelFeatures reads an image-only obs_mode's proprioception ({PROPRIOCEPTION_SIZE} "
                             f"values), got {observation_space['observation'].shape}")
        if not (isinstance(shift, int) and 0 <= shift <= 8):
            raise ValueError(f"shift must be an integer number of pixels in [0, 8], got {shift!r}")
        if not (isinstance(auxiliary_weight, (int, float)) and 0 <= auxiliary_weight <= 100):
            raise ValueError(f"auxiliary_weight must be a number in [0, 100], got {auxiliary_weight!r}")
        keys = {name: [k for k in (f"{name}_rgb", f"{name}_depth") if k in observation_space.spaces]
                for name in cameras}
        n_goal = observation_space["desired_goal"].shape[0]
        features_dim = 2 * keypoints * len(cameras) + PROPRIOCEPTION_SIZE + n_goal + 3 + AUXILIARY_SIZE
        super().__init__(observation_space, features_dim=features_dim)
        self.keys, self.shift = keys, shift
        self.cnns = nn.ModuleDict()
        for name, image_keys in keys.items():
            channels = sum(observation_space[k].shape[0] for k in image_keys)
            _, height, width = observation_space[image_keys[0]].shape
            conv = nn.Sequential(
                nn.Conv2d(channels, 16, 5, stride=2), nn.ReLU(),  # 64 px -> 30 -> 14 -> 12: strided, for the CPU
                nn.Conv2d(16, 32, 3, stride=2), nn.ReLU(),
                nn.Conv2d(32, keypoints, 3))
            with th.no_grad():
                _, _, h, w = conv(th.zeros(1, channels, height, width)).shape
            self.cnns[name] = nn.Sequential(conv, SpatialSoftmax(h, w))
        scale = th.ones(PROPRIOCEPTION_SIZE)
        for name in PROPRIOCEPTION_FIELDS:
            scale[OBSERVATION_SLICES[name]] = COARSE_SCALES[name]
        self.register_buffer("proprioception_scale", scale)
        self.register_buffer("goal_scale", th.tensor([0.3, 0.3, 0.3] + [1.0] * (n_goal - 3)))
        n_seen = features_dim - AUXILIARY_SIZE  # what the head reads: everything but its own estimate
        self.auxiliary_head = nn.Sequential(nn.Linear(n_seen, 128), nn.ReLU(), nn.Linear(128, AUXILIARY_SIZE))
        self.auxiliary_size, self.auxiliary_weight = AUXILIARY_SIZE, float(auxiliary_weight)
        self.last_auxiliary: th.Tensor | None = None  # the last forward's estimate, for the cloning loss
        self._tool = OBSERVATION_SLICES["tool_position"]

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        parts = []
        for name, image_keys in self.keys.items():
            images = th.cat([observations[k] for k in image_keys], dim=1)
            if self.training and self.shift:
                images = _random_shift(images, self.shift)
            parts.append(self.cnns[name](images))
        proprioception, goal = observations["observation"], observations["desired_goal"]
        goal_minus_tool = th.tanh((goal[..., :3] - proprioception[..., self._tool]) / _GOAL_FINE_SCALE)
        parts += [proprioception / self.proprioception_scale, goal / self.goal_scale, goal_minus_tool]
        seen = th.cat(parts, dim=-1)
        self.last_auxiliary = self.auxiliary_head(seen)
        return th.cat([seen, self.last_auxiliary], dim=-1)

    auxiliary_targets = staticmethod(auxiliary_targets)  # what the cloning fits the head to (agents.cloning)
