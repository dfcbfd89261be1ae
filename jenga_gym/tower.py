"""Geometry of the Jenga tower: the block and the 54 slots the arm fills.

A standard block is 0.075 x 0.025 x 0.015 m. The tower has 18 layers of 3 blocks; layer k's
top face is at z = 0.015 (k + 1) and the blocks' long axis turns 90 deg from one layer to the
next. Its footprint is the report's (vertices v1..v8): x in [0, 0.075], y in [0.25, 0.325].
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from jenga_gym.validation import is_int_in

__all__ = ["BlockSpec", "TowerLayout"]


@dataclass(frozen=True)
class BlockSpec:
    """A Jenga block: a box with its long axis along its local x.

    :param length: along the long axis (m)
    :param width: across, in the layer's plane (m)
    :param height: vertical (m)
    :param density: beech/birch (kg/m^3)
    """

    length: float = 0.075
    width: float = 0.025
    height: float = 0.015
    density: float = 600.0

    def __post_init__(self) -> None:
        for name in ("length", "width", "height", "density"):
            value = getattr(self, name)
            if not (isinstance(value, numbers.Real) and not isinstance(value, bool)
                    and math.isfinite(value) and value > 0):
                raise ValueError(f"BlockSpec.{name} must be finite and > 0, got {value!r}")
            object.__setattr__(self, name, float(value))

    @property
    def size(self) -> tuple[float, float, float]:
        return (self.length, self.width, self.height)

    @property
    def half_extents(self) -> tuple[float, float, float]:
        return (self.length / 2, self.width / 2, self.height / 2)

    @property
    def mass(self) -> float:
        """Mass (kg): about 16.9 g for the standard block."""
        return self.length * self.width * self.height * self.density

    @property
    def inertia(self) -> tuple[float, float, float]:
        """Principal moments of inertia of the solid box about its centre (kg m^2)."""
        m, a, b, c = self.mass, self.length, self.width, self.height
        return (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)


@dataclass(frozen=True)
class TowerLayout:
    """Where each of the tower's blocks goes.

    :param block: the block
    :param center: the footprint's centre on the table (x, y) (m)
    :param n_layers: number of layers
    :param blocks_per_layer: blocks side by side in a layer
    :param gap: clearance between neighbours in a layer (m); 0.5-1 mm keeps a neighbour that
        settled into the slot from being hit (docs/physics.md)
    :param first_layer_yaw: heading of layer 0's long axis (rad); each layer adds 90 deg
    """

    block: BlockSpec = BlockSpec()
    center: tuple[float, float] = (0.0375, 0.2875)
    n_layers: int = 18
    blocks_per_layer: int = 3
    gap: float = 0.0008
    first_layer_yaw: float = 0.0

    def __post_init__(self) -> None:
        if not is_int_in(self.n_layers, 1, 100):
            raise ValueError(f"TowerLayout.n_layers must be an int in [1, 100], got {self.n_layers!r}")
        if not is_int_in(self.blocks_per_layer, 1, 10):
            raise ValueError(f"TowerLayout.blocks_per_layer must be an int in [1, 10], got {self.blocks_per_layer!r}")
        if not (math.isfinite(self.gap) and 0.0 <= self.gap <= 0.01):
            raise ValueError(f"TowerLayout.gap must be in [0, 0.01] m, got {self.gap!r}")
        if len(self.center) != 2 or not all(math.isfinite(c) for c in self.center):
            raise ValueError(f"TowerLayout.center must be two finite numbers (m), got {self.center!r}")
        if not math.isfinite(self.first_layer_yaw):
            raise ValueError(f"TowerLayout.first_layer_yaw must be finite (rad), got {self.first_layer_yaw!r}")

    @property
    def n_blocks(self) -> int:
        return self.n_layers * self.blocks_per_layer

    @property
    def pitch(self) -> float:
        """Centre-to-centre distance of neighbours in a layer (m)."""
        return self.block.width + self.gap

    @property
    def height(self) -> float:
        """Height of the finished tower (m): 0.27 m for 18 layers."""
        return self.n_layers * self.block.height

    def layer_yaw(self, layer: int) -> float:
        """Heading of the long axis of the blocks in ``layer`` (rad)."""
        self._check_layer(layer)
        return self.first_layer_yaw + (math.pi / 2) * (layer % 2)

    def slot_index(self, layer: int, index: int) -> int:
        """Build order of the slot: 0 for (0, 0) ... n_blocks - 1 for the last."""
        self._check_layer(layer)
        if not is_int_in(index, 0, self.blocks_per_layer - 1):
            raise ValueError(f"slot index must be an int in [0, {self.blocks_per_layer - 1}], got {index!r}")
        return int(layer) * self.blocks_per_layer + int(index)

    def slot_of(self, slot: int) -> tuple[int, int]:
        """(layer, index) of the slot with build order ``slot``."""
        if not is_int_in(slot, 0, self.n_blocks - 1):
            raise ValueError(f"slot must be an int in [0, {self.n_blocks - 1}], got {slot!r}")
        return divmod(int(slot), self.blocks_per_layer)

    def slot_pose(self, layer: int, index: int) -> tuple[np.ndarray, float]:
        """Pose of a placed block's top-face centre: where the suction cup puts it.

        :return: (position (3,) in frame {0} (m), yaw of the long axis (rad))
        """
        self.slot_index(layer, index)
        yaw = self.layer_yaw(layer)
        offset = (index - (self.blocks_per_layer - 1) / 2) * self.pitch
        # Neighbours sit side by side across the long axis.
        across = (-math.sin(yaw), math.cos(yaw))
        position = np.array(
            [
                self.center[0] + offset * across[0],
                self.center[1] + offset * across[1],
                self.block.height * (layer + 1),
            ]
        )
        return position, yaw

    def block_center(self, layer: int, index: int) -> tuple[np.ndarray, float]:
        """Pose of a placed block's centre of mass: (position (3,) (m), yaw (rad))."""
        position, yaw = self.slot_pose(layer, index)
        position[2] -= self.block.height / 2
        return position, yaw

    def all_slot_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Top-face poses of every slot in build order: positions (n, 3) and yaws (n,)."""
        poses = [self.slot_pose(*self.slot_of(i)) for i in range(self.n_blocks)]
        return np.array([p for p, _ in poses]), np.array([y for _, y in poses])

    def footprint(self) -> tuple[float, float, float, float]:
        """Nominal footprint (x_min, x_max, y_min, y_max) of the report's tower (m)."""
        half = self.block.length / 2
        return (self.center[0] - half, self.center[0] + half, self.center[1] - half, self.center[1] + half)

    def _check_layer(self, layer: int) -> None:
        if not is_int_in(layer, 0, self.n_layers - 1):
            raise ValueError(f"layer must be an int in [0, {self.n_layers - 1}], got {layer!r}")
