"""The simulation: every PyBullet call of the project, and nothing of the task built on it.

:class:`PhysicsConfig` (how the world is stepped, with its presets) and :class:`FeederConfig` (the
pick station) configure a :class:`JengaScene`: the :class:`World` with its table and
:class:`Camera`, the servo :class:`Arm`, its :class:`Suction` cup and the :class:`Blocks`. The
observation's cameras (:class:`CameraConfig`: the scene's and the wrist's, RGB and metric depth) render
through a :class:`CameraRig`.
Importing this package imports PyBullet.
"""

from jenga_gym.sim.arm import Arm
from jenga_gym.sim.blocks import Blocks
from jenga_gym.sim.camera import CameraConfig, CameraRig
from jenga_gym.sim.config import PhysicsConfig
from jenga_gym.sim.scene import FeederConfig, JengaScene
from jenga_gym.sim.suction import Suction
from jenga_gym.sim.world import Camera, World

__all__ = ["PhysicsConfig", "FeederConfig", "JengaScene", "World", "Camera", "CameraConfig", "CameraRig", "Arm",
           "Suction", "Blocks"]
