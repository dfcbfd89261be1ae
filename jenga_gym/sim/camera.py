"""Cameras of the observation: a fixed scene camera and a wrist camera on the tool, RGB and metric depth.

A :class:`CameraConfig` says where a camera is and what it sees; :class:`CameraRig` renders every camera of
an environment from the PyBullet client, with the TinyRenderer (no display, no GPU) or EGL.

Images are uint8, channels first (the layout SB3's CNNs take, so no wrapper transposes them). Depth is linear
in metres between the camera's clipping planes:
``depth_m = near + value / 255 * (far - near)``; 255 also stands for anything at ``far`` or beyond (the
background). :meth:`CameraRig.params` gives each camera's intrinsics and extrinsics, in OpenCV's convention
(x right, y down, z forward) as ManiSkill names them, so a pixel and its depth give a point in frame {0}.
"""

from __future__ import annotations

import glob
import math
import pkgutil
from dataclasses import dataclass

import numpy as np
import pybullet as p

from jenga_gym.validation import is_finite_number, is_int_in

__all__ = ["CameraConfig", "CameraRig", "SCENE_CAMERA", "WRIST_CAMERA", "CAMERA_PRESETS", "RENDERERS",
           "decode_depth"]

RENDERERS = ("auto", "tiny", "egl")
_MOUNTS = ("world", "tool")
# OpenGL's camera looks along -z with y up; OpenCV's along +z with y down.
_GL_TO_CV = np.diag([1.0, -1.0, -1.0, 1.0])


@dataclass(frozen=True)
class CameraConfig:
    """One camera.

    :param name: prefix of its observation keys (``"scene"`` gives ``scene_rgb`` and ``scene_depth``)
    :param width: image width (px), in [8, 1024]
    :param height: image height (px), in [8, 1024]
    :param fov: vertical field of view (rad), in (0, pi)
    :param near: near clipping plane, and the depth encoding's 0 (m)
    :param far: far clipping plane, and the depth encoding's 255 (m); > ``near``
    :param mount: ``"world"``: fixed, ``eye``, ``target`` and ``up`` in frame {0}; ``"tool"``: moves with the
        tool, all three in the tool frame {E} (whose z axis points up, away from the cup, in a top-down pose)
    :param eye: the camera's position (m)
    :param target: the point it looks at (m)
    :param up: the direction that is up in its image
    """

    name: str = "scene"
    width: int = 84
    height: int = 84
    fov: float = math.radians(46.0)
    near: float = 0.3
    far: float = 1.3
    mount: str = "world"
    eye: tuple[float, float, float] = (0.42, 0.72, 0.42)
    target: tuple[float, float, float] = (-0.07, 0.20, 0.20)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        if not (isinstance(self.name, str) and self.name.isidentifier()):
            raise ValueError(f"camera name must be an identifier (it prefixes observation keys), got {self.name!r}")
        for side in ("width", "height"):
            if not is_int_in(getattr(self, side), 8, 1024):
                raise ValueError(f"camera {self.name!r}: {side} must be an int in [8, 1024] px, got "
                                 f"{getattr(self, side)!r}")
        if not (is_finite_number(self.fov) and 0.0 < self.fov < math.pi):
            raise ValueError(f"camera {self.name!r}: fov must be an angle in (0, pi) rad, got {self.fov!r}")
        if not (is_finite_number(self.near) and is_finite_number(self.far) and 0.0 < self.near < self.far <= 20.0):
            raise ValueError(f"camera {self.name!r}: near and far must satisfy 0 < near < far <= 20 m, got "
                             f"near {self.near!r}, far {self.far!r}")
        if self.mount not in _MOUNTS:
            raise ValueError(f"camera {self.name!r}: mount must be one of {list(_MOUNTS)}, got {self.mount!r}")
        for what in ("eye", "target", "up"):
            value = getattr(self, what)
            try:
                vector = tuple(float(v) for v in value)
            except (TypeError, ValueError):
                vector = ()
            if len(vector) != 3 or not all(math.isfinite(v) for v in vector):
                raise ValueError(f"camera {self.name!r}: {what} must be three finite numbers (m), got {value!r}")
            object.__setattr__(self, what, vector)  # a list (as JSON gives) becomes a tuple
        look = np.subtract(self.target, self.eye)
        if np.linalg.norm(look) < 1e-6 or np.linalg.norm(np.cross(look, self.up)) < 1e-6 * np.linalg.norm(look):
            raise ValueError(f"camera {self.name!r}: target must differ from eye, and up must not be along the "
                             f"line of sight (eye {self.eye}, target {self.target}, up {self.up})")

    @property
    def depth_step(self) -> float:
        """Metres per level of the uint8 depth image."""
        return (self.far - self.near) / 255.0

    def intrinsics(self) -> np.ndarray:
        """The 3x3 pinhole matrix K (px) in OpenCV's convention: pixel (u, v) = K (x/z, y/z, 1), the
        centre of the top-left pixel at (0, 0)."""
        f = 0.5 * self.height / math.tan(0.5 * self.fov)  # square pixels: the same focal length across
        return np.array([[f, 0.0, 0.5 * self.width - 0.5], [0.0, f, 0.5 * self.height - 0.5], [0.0, 0.0, 1.0]])


# The fixed camera of the rendered frames, at an image size a CNN takes.
SCENE_CAMERA = CameraConfig()
# Beside the cup, 4 cm off the tool's x axis and 5 cm above its tip, looking 10 cm down along the cup: the
# block under the cup, and the slot under the held block, stay in view.
WRIST_CAMERA = CameraConfig(name="wrist", mount="tool", fov=math.radians(70.0), near=0.02, far=0.52,
                            eye=(-0.04, 0.0, 0.05), target=(0.0, 0.0, -0.10), up=(1.0, 0.0, 0.0))
CAMERA_PRESETS = {camera.name: camera for camera in (SCENE_CAMERA, WRIST_CAMERA)}


def decode_depth(image: np.ndarray, camera: CameraConfig) -> np.ndarray:
    """Metric depth (m, float32, along the optical axis) of a uint8 depth image of ``camera``."""
    return (camera.near + np.asarray(image, dtype=np.float32) * np.float32(camera.depth_step)).astype(np.float32)


def _gpu_present() -> bool:
    """A render node of a GPU driver: EGL then renders in hardware (with Mesa's software EGL alone it is
    about 20x slower than the TinyRenderer here: 30 ms against 1.5 ms for 84 x 84)."""
    return bool(glob.glob("/dev/nvidia[0-9]*") or glob.glob("/dev/dri/renderD*"))


class CameraRig:
    """Renders the cameras of one PyBullet client.

    :param client: the PyBullet client
    :param cameras: the cameras, their names distinct
    :param renderer: ``"tiny"`` (PyBullet's CPU TinyRenderer), ``"egl"`` (PyBullet's EGL plugin; a GPU
        renders it when the machine has one), or ``"auto"``: EGL when a GPU render node is present, else tiny
    """

    def __init__(self, client: int, cameras: tuple[CameraConfig, ...], renderer: str = "auto"):
        if renderer not in RENDERERS:
            raise ValueError(f"camera renderer must be one of {list(RENDERERS)}, got {renderer!r}")
        names = [c.name for c in cameras]
        if len(set(names)) != len(names):
            raise ValueError(f"camera names must be distinct, got {names}")
        self.client = client
        self.cameras = tuple(cameras)
        if renderer == "auto":
            renderer = "egl" if _gpu_present() else "tiny"
        self.renderer = renderer
        self._plugin = -1
        if renderer == "egl":
            egl = pkgutil.get_loader("eglRenderer")
            self._plugin = -1 if egl is None else p.loadPlugin(egl.get_filename(), "_eglRendererPlugin",
                                                                physicsClientId=client)
            if self._plugin < 0:
                raise RuntimeError("camera renderer 'egl': PyBullet's EGL plugin did not load here; use 'tiny'")
        self._flag = p.ER_BULLET_HARDWARE_OPENGL if renderer == "egl" else p.ER_TINY_RENDERER
        self._projections = {c.name: p.computeProjectionMatrixFOV(math.degrees(c.fov), c.width / c.height, c.near,
                                                                  c.far) for c in cameras}
        self._fixed_views = {c.name: p.computeViewMatrix(c.eye, c.target, c.up) for c in cameras if c.mount == "world"}

    def view_matrix(self, camera: CameraConfig, tool_position: np.ndarray, tool_quaternion: np.ndarray) -> np.ndarray:
        """The 4x4 world-to-camera transform in OpenGL's convention (the camera looks along its -z)."""
        if camera.mount == "world":
            view = self._fixed_views[camera.name]
        else:
            rotation = np.array(p.getMatrixFromQuaternion(tool_quaternion)).reshape(3, 3)
            eye = tool_position + rotation @ camera.eye
            view = p.computeViewMatrix(eye, tool_position + rotation @ camera.target, rotation @ camera.up)
        return np.array(view).reshape(4, 4, order="F")  # PyBullet's matrices are column-major

    def render(self, tool_position: np.ndarray, tool_quaternion: np.ndarray,
               rgb: bool = True, depth: bool = True) -> dict[str, np.ndarray]:
        """``{name}_rgb`` (3, height, width) and ``{name}_depth`` (1, height, width) uint8 images of every
        camera, as asked: channels first, as SB3's CNNs take them (no transposing wrapper)."""
        out = {}
        for camera in self.cameras:
            view = self.view_matrix(camera, tool_position, tool_quaternion)
            _, _, rgba, zbuffer, _ = p.getCameraImage(camera.width, camera.height, view.ravel(order="F").tolist(),
                                                      self._projections[camera.name], renderer=self._flag,
                                                      flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.client)
            shape = (camera.height, camera.width)
            if rgb:
                rgba = np.asarray(rgba, dtype=np.uint8).reshape(*shape, 4)
                out[f"{camera.name}_rgb"] = np.ascontiguousarray(rgba[..., :3].transpose(2, 0, 1))
            if depth:
                out[f"{camera.name}_depth"] = self._encode_depth(np.asarray(zbuffer, np.float64).reshape(shape),
                                                                 camera)[None]
        return out

    @staticmethod
    def _encode_depth(zbuffer: np.ndarray, camera: CameraConfig) -> np.ndarray:
        """OpenGL's non-linear depth buffer in [0, 1] as the uint8 metric encoding (module docstring)."""
        near, far = camera.near, camera.far
        metres = far * near / (far - (far - near) * zbuffer)
        return np.clip(np.rint((metres - near) / camera.depth_step), 0, 255).astype(np.uint8)

    def params(self, tool_position: np.ndarray, tool_quaternion: np.ndarray) -> dict[str, dict[str, np.ndarray]]:
        """Per camera: ``intrinsic_cv`` (3x3), ``extrinsic_cv`` (4x4, frame {0} to the camera, OpenCV axes),
        ``cam2world_gl`` (4x4, the camera's pose in frame {0}, OpenGL axes) and ``depth_range`` (near, far) (m)."""
        out = {}
        for camera in self.cameras:
            view = self.view_matrix(camera, tool_position, tool_quaternion)
            out[camera.name] = {"intrinsic_cv": camera.intrinsics(), "extrinsic_cv": _GL_TO_CV @ view,
                                "cam2world_gl": np.linalg.inv(view), "depth_range": np.array([camera.near, camera.far])}
        return out

    def close(self) -> None:
        if self._plugin >= 0 and p.isConnected(self.client):
            p.unloadPlugin(self._plugin, physicsClientId=self.client)
        self._plugin = -1
