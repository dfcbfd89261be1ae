"""The observation vector of ``JengaTower-v0``: named fields, each filled by its own function.

The layout (:data:`OBSERVATION_LAYOUT`) is part of the environment's interface: shipped models, the
scripted expert (through :func:`obs_field`) and recorded datasets read fields by their place in it.
A camera's observation is another builder over the same inputs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from jenga_gym.envs.placement import PlacementTask
from jenga_gym.sim.scene import SceneState
from jenga_gym.success import block_yaw

__all__ = ["OBSERVATION_LAYOUT", "OBSERVATION_SLICES", "OBS_SIZE", "PROPRIOCEPTION_FIELDS", "PROPRIOCEPTION_SIZE",
           "TOP_SLOTS", "cut_observation", "obs_field", "Readings", "ObservationBuilder"]

TOP_SLOTS = 6  # the target's layer and the one below it, as seen in the observation

OBSERVATION_LAYOUT: tuple[tuple[str, int], ...] = (
    ("joint_angles", 5),
    ("joint_velocities", 5),
    ("joint_goal", 5),
    ("tool_position", 3),
    ("tool_yaw_cos_sin", 2),
    ("target_tool_position", 3),
    ("target_tool_yaw_cos_sin", 2),
    ("suction_on_held", 2),
    ("block_position", 3),
    ("block_yaw_cos_sin_2", 2),
    ("block_up_z", 1),
    ("block_velocity", 3),
    ("block_minus_tool", 3),
    ("block_yaw_in_tool_cos_sin_2", 2),
    ("slot_position", 3),
    ("slot_yaw_cos_sin_2", 2),
    ("slot_minus_block", 3),
    ("tower_top", 4 * TOP_SLOTS),
)
OBSERVATION_SLICES: dict[str, slice] = {}  # field name -> its slice of the observation vector
_offset = 0
for _name, _size in OBSERVATION_LAYOUT:
    OBSERVATION_SLICES[_name] = slice(_offset, _offset + _size)
    _offset += _size
OBS_SIZE = _offset
# What the arm senses of itself: the layout's first fields, so obs_field reads them in either vector. The
# image-only observation modes keep these and drop every block, slot and tower field.
PROPRIOCEPTION_FIELDS = ("joint_angles", "joint_velocities", "joint_goal", "tool_position", "tool_yaw_cos_sin",
                         "target_tool_position", "target_tool_yaw_cos_sin", "suction_on_held")
assert tuple(name for name, _ in OBSERVATION_LAYOUT[:len(PROPRIOCEPTION_FIELDS)]) == PROPRIOCEPTION_FIELDS
PROPRIOCEPTION_SIZE = OBSERVATION_SLICES[PROPRIOCEPTION_FIELDS[-1]].stop


def cut_observation(observation: Mapping[str, np.ndarray], keys, size: int) -> dict[str, np.ndarray]:
    """An observation of one obs_mode cut to what another sees: only ``keys``, and the ``observation`` vector
    cut to its first ``size`` values (the proprioception, :data:`PROPRIOCEPTION_SIZE`, for an image-only mode).
    Arrays with leading axes (a batch, an episode) are cut along the last one. So a camera policy reads an
    ``obs_mode="state+rgbd"`` observation, which the scripted expert can read too.

    :raise ValueError: a key ``observation`` lacks, or a vector neither ``size`` long nor cuttable to it
    """
    missing = sorted(set(keys) - set(observation))
    if missing:
        raise ValueError(f"the observation has no {missing} (it has {sorted(observation)}): record or run it "
                         f"with the policy's obs_mode, or 'state+rgbd'")
    cut = {k: observation[k] for k in keys}
    vector = np.asarray(cut["observation"])
    if vector.shape[-1] != size:
        if not (size == PROPRIOCEPTION_SIZE and vector.shape[-1] == OBS_SIZE):
            raise ValueError(f"an observation vector of {vector.shape[-1]} values cannot be cut to {size} (only the "
                             f"state's {OBS_SIZE} to the proprioception's {PROPRIOCEPTION_SIZE})")
        cut["observation"] = vector[..., :PROPRIOCEPTION_SIZE]
    return cut


def obs_field(observation: np.ndarray, name: str) -> np.ndarray:
    """One named field of an ``observation`` vector (see ``OBSERVATION_LAYOUT``)."""
    return np.asarray(observation)[..., OBSERVATION_SLICES[name]]


@dataclass(slots=True)
class Readings:
    """What the fields are made of: the scene's state, the task, and the quantities several fields share.

    :param state: the scene after the step
    :param task: the placement under way (its block, slot and tower)
    :param goal_position: tool position at the servos' goal (m)
    :param goal_yaw: tool heading at the servos' goal (rad)
    """

    state: SceneState
    task: PlacementTask
    goal_position: np.ndarray
    goal_yaw: float
    tool_yaw: float = 0.0
    block_position: np.ndarray | None = None
    block_quaternion: np.ndarray | None = None
    block_yaw: float = 0.0

    def __post_init__(self) -> None:
        block = self.task.block
        self.tool_yaw = float(block_yaw(self.state.tool_quaternion))  # the tool frame's x axis, as a block's
        self.block_position = self.state.block_positions[block]
        self.block_quaternion = self.state.block_quaternions[block]
        self.block_yaw = float(block_yaw(self.block_quaternion))


# numpy's cos and sin for the doubled headings, as they have always been computed (math's may differ
# in the last bit); math's for the tool's headings.
_cos, _sin = np.cos, np.sin


def _doubled(angle: float) -> tuple[float, float]:
    return _cos(2 * angle), _sin(2 * angle)


def _tower_top(r: Readings) -> np.ndarray:
    """(filled, dx, dy, dz of the block from its slot (m)) of the target's layer and the one below."""
    task = r.task
    per_layer = task.layout.blocks_per_layer
    out = np.zeros((TOP_SLOTS, 4))
    first = (task.slot // per_layer - 1) * per_layer
    positions, filled = r.state.block_positions, task.slot_block
    for k, slot in enumerate(range(first, first + TOP_SLOTS)):
        if slot < 0 or slot not in filled:
            continue
        out[k, 0] = 1.0
        out[k, 1:] = positions[filled[slot]] - task.slot_centres[slot]
    return out.ravel()


# One function per field of OBSERVATION_LAYOUT, in its order.
FIELDS: dict[str, Callable[[Readings], object]] = {
    "joint_angles": lambda r: r.state.q,
    "joint_velocities": lambda r: r.state.qd,
    "joint_goal": lambda r: r.state.joint_goal,
    "tool_position": lambda r: r.state.tool_position,
    "tool_yaw_cos_sin": lambda r: (math.cos(r.tool_yaw), math.sin(r.tool_yaw)),
    "target_tool_position": lambda r: r.goal_position,
    "target_tool_yaw_cos_sin": lambda r: (math.cos(r.goal_yaw), math.sin(r.goal_yaw)),
    "suction_on_held": lambda r: (float(r.state.suction_on), float(r.state.held is not None)),
    "block_position": lambda r: r.block_position,
    "block_yaw_cos_sin_2": lambda r: _doubled(r.block_yaw),
    "block_up_z": lambda r: 1.0 - 2.0 * (r.block_quaternion[0] ** 2 + r.block_quaternion[1] ** 2),
    "block_velocity": lambda r: r.state.block_velocity,
    "block_minus_tool": lambda r: r.block_position - r.state.tool_position,
    "block_yaw_in_tool_cos_sin_2": lambda r: _doubled(r.block_yaw - r.tool_yaw),
    "slot_position": lambda r: r.task.slot_center,
    "slot_yaw_cos_sin_2": lambda r: _doubled(r.task.slot_yaw),
    "slot_minus_block": lambda r: r.task.slot_center - r.block_position,
    "tower_top": _tower_top,
}
assert tuple(FIELDS) == tuple(name for name, _ in OBSERVATION_LAYOUT)


class ObservationBuilder:
    """The ``observation`` vector: each field of ``OBSERVATION_LAYOUT`` from its function in ``FIELDS``,
    filled in float64 and made float32 once (as one concatenation would).

    :param proprioception_only: only the :data:`PROPRIOCEPTION_FIELDS` (the image-only observation modes)
    """

    def __init__(self, proprioception_only: bool = False) -> None:
        names = PROPRIOCEPTION_FIELDS if proprioception_only else tuple(FIELDS)
        self.size = PROPRIOCEPTION_SIZE if proprioception_only else OBS_SIZE
        self._fields = [(OBSERVATION_SLICES[name], FIELDS[name]) for name in names]

    def build(self, readings: Readings) -> np.ndarray:
        observation = np.empty(self.size)
        for where, fill in self._fields:
            observation[where] = fill(readings)
        return observation.astype(np.float32)
