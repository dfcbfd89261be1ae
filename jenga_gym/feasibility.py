"""Can this arm reach and hold every pose the tower asks of it? The kinematic and static half of
``jenga-design`` (the expert's builds are the other half, in :mod:`agents.design`).

For each of the tower's slots (the cup on the placed block's top face), the feeder's pick pose (at its
nominal position and at the corners of its jitter) and the home pose, :func:`reach_table` solves the
report's top-down IK on either elbow branch and keeps the solution farthest from the joint limits; it
gives the smallest margin to a limit of joints 1-4 (q5 is free: the cup holds a block at any heading, so
the expert picks the grasp heading that suits), how far the pose is from the edge of the top-down
workspace along the radius (in or out, at its height), and how far the tool can rise above it
(the expert carries a block 3 cm over the tower's top). :func:`load_table` gives the static torque of
every joint at each slot with a block in the cup, from the URDF's link masses, against the servo
torque limits the simulation applies.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from jenga_gym.envs.jenga_tower import HOME_TOOL  # m: where an episode starts
from jenga_gym.kinematics import JOINT_NAMES, ArmSpec, UnreachableError, inverse_kinematics
from jenga_gym.sim.scene import FeederConfig
from jenga_gym.tower import TowerLayout

__all__ = ["PoseReach", "PoseLoad", "reach_pose", "build_poses", "reach_table", "load_table", "RISE_CAP"]

RISE_CAP = 0.10  # m: the rise above a pose is searched up to this
_SEARCH = 0.30  # m: the radial edge is searched this far in and out
_BISECTIONS = 20  # 0.3 m / 2^20: well under a micrometre


@dataclass(frozen=True)
class PoseReach:
    """One pose of the build and how well the arm reaches it.

    :param name: ``"slot 17"``, ``"feeder"``, ``"feeder corner 2"`` or ``"home"``
    :param position: tool-tip target (m)
    :param reachable: whether the top-down IK has a solution within the joint limits
    :param elbow: the branch used (``"down"`` or ``"up"``), or ``None``
    :param q: the solution (rad), or ``None``
    :param margin: smallest distance of q1..q4 to a limit (rad), or ``None``
    :param binding_joint: the joint with that margin (``"q3"``), or ``None``
    :param edge_distance: distance along the radius to the edge of the reachable top-down poses at this
        height, inward or outward, whichever is nearer (m); 0 when unreachable
    :param rise: how far the tool can rise straight above the pose, up to ``RISE_CAP`` (m)
    :param problem: the IK's reason when unreachable
    """

    name: str
    position: tuple[float, float, float]
    reachable: bool
    elbow: str | None
    q: tuple[float, ...] | None
    margin: float | None
    binding_joint: str | None
    edge_distance: float
    rise: float
    problem: str | None = None

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class PoseLoad:
    """The static torques at one slot with a block in the cup.

    :param name: the slot
    :param torques: per joint (N m, absolute)
    :param ratios: each torque over its servo's limit
    :param binding_joint: the joint with the largest ratio
    """

    name: str
    torques: tuple[float, ...]
    ratios: tuple[float, ...]
    binding_joint: str

    def as_dict(self) -> dict:
        return asdict(self)


def _solve(spec: ArmSpec, position) -> tuple[np.ndarray, str] | tuple[None, str]:
    """The top-down solution farthest from the limits (either elbow), or None and the IK's reason."""
    best, problem = None, ""
    for elbow in ("down", "up"):
        try:
            q = inverse_kinematics(tuple(float(v) for v in position), None, elbow=elbow, spec=spec)
        except UnreachableError as exc:
            problem = problem or str(exc)
            continue
        if best is None or _margin(spec, q)[0] > _margin(spec, best[0])[0]:
            best = (q, elbow)
    return (best if best is not None else (None, problem))


def _margin(spec: ArmSpec, q: np.ndarray) -> tuple[float, int]:
    """Smallest distance of q1..q4 to a limit (rad), and that joint's index."""
    lo, hi = np.array(spec.q_min[:4]), np.array(spec.q_max[:4])
    room = np.minimum(q[:4] - lo, hi - q[:4])
    return float(room.min()), int(room.argmin())


def _reachable(spec: ArmSpec, position) -> bool:
    return _solve(spec, position)[0] is not None


def _bisect(spec: ArmSpec, start: np.ndarray, direction: np.ndarray, span: float) -> float:
    """How far from a reachable ``start`` along ``direction`` the poses stay reachable, up to ``span``."""
    if _reachable(spec, start + span * direction):
        return span  # (a gap in the workspace past the edge is not looked for)
    lo, hi = 0.0, span
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _reachable(spec, start + mid * direction) else (lo, mid)
    return lo


def reach_pose(spec: ArmSpec, name: str, position) -> PoseReach:
    """:class:`PoseReach` of one tool-tip target."""
    position = np.asarray(position, dtype=float)
    q, how = _solve(spec, position)
    if q is None:
        return PoseReach(name, tuple(position.tolist()), False, None, None, None, None, 0.0, 0.0, how)
    margin, joint = _margin(spec, q)
    radial = np.array([position[0], position[1], 0.0])
    radial = radial / np.linalg.norm(radial) if np.linalg.norm(radial) > 1e-9 else np.array([0.0, 1.0, 0.0])
    edge = min(_bisect(spec, position, radial, _SEARCH), _bisect(spec, position, -radial, _SEARCH))
    rise = _bisect(spec, position, np.array([0.0, 0.0, 1.0]), RISE_CAP)
    return PoseReach(name, tuple(position.tolist()), True, how, tuple(q.tolist()), margin, JOINT_NAMES[joint],
                     edge, rise)


def build_poses(layout: TowerLayout, feeder: FeederConfig) -> list[tuple[str, np.ndarray]]:
    """Every pose a build asks for: the slots (the cup on each placed block's top face), the feeder's pick
    pose (nominal, then the four corners of its position jitter) and the home pose."""
    poses = [(f"slot {i}", layout.slot_pose(*layout.slot_of(i))[0]) for i in range(layout.n_blocks)]
    fx, fy = feeder.position
    top = layout.block.height  # a block lies flat at the feeder: its top face at one block's height
    poses.append(("feeder", np.array([fx, fy, top])))
    j = feeder.jitter_xy
    for k, (dx, dy) in enumerate(((-j, -j), (j, -j), (-j, j), (j, j))):
        poses.append((f"feeder corner {k}", np.array([fx + dx, fy + dy, top])))
    poses.append(("home", np.array(HOME_TOOL)))
    return poses


def reach_table(spec: ArmSpec, layout: TowerLayout | None = None, feeder: FeederConfig | None = None
                ) -> list[PoseReach]:
    """:class:`PoseReach` of every pose of :func:`build_poses`."""
    return [reach_pose(spec, name, position)
            for name, position in build_poses(layout or TowerLayout(), feeder or FeederConfig())]


def load_table(spec: ArmSpec, reach: list[PoseReach], layout: TowerLayout | None = None) -> list[PoseLoad]:
    """:class:`PoseLoad` at every reachable slot of ``reach``, a block in the cup."""
    from jenga_gym.sim.statics import static_torques  # the one PyBullet call of the design check

    layout = layout or TowerLayout()
    slots = [r for r in reach if r.name.startswith("slot") and r.reachable]
    if not slots:
        return []
    torques = np.abs(static_torques(spec, np.array([r.q for r in slots]), layout.block.mass,
                                    layout.block.height / 2))
    limits = np.array(spec.effort_limits)
    loads = []
    for r, tau in zip(slots, torques, strict=True):
        ratios = tau / limits
        loads.append(PoseLoad(r.name, tuple(tau.tolist()), tuple(ratios.tolist()), JOINT_NAMES[int(ratios.argmax())]))
    return loads
