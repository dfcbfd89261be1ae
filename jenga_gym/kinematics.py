"""Kinematics of the report's 5-DOF arm: DH chain, forward and analytic inverse kinematics.

Pure numpy, SI units, radians. The arm follows the modified (Craig) DH convention of the
kinematics report, ``T_i = Dx(a_{i-1}) Rx(alpha_{i-1}) Dz(d_i) Rz(theta_i)``:

====  ========  ===========  =====  ============
i     a_{i-1}   alpha_{i-1}  d_i    theta_i
====  ========  ===========  =====  ============
1     0         0            d1     q1 + 90 deg
2     0         90 deg       0      q2
3     d2        0            0      q3
4     d3        0            0      q4 + 90 deg
5     0         90 deg       d4     q5
E     0         180 deg      -d5    0
====  ========  ===========  =====  ============

Frame {0} is the robot base on the table (table top z = 0). The report's inverse kinematics
keeps the tool pointing straight down (``q2 + q3 + q4 = -90 deg``); the tool frame is then
``R_0E = Rz(psi)`` with ``psi = 90 deg + q1 - q5``, so ``q5`` sets the heading (yaw) of what
the tool holds. ``docs/report_errata.md`` gives the resolved parameters and the report's errata.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = [
    "ArmSpec",
    "UnreachableError",
    "JOINT_NAMES",
    "dh_table",
    "chain_frames",
    "forward_kinematics",
    "inverse_kinematics",
    "inverse_kinematics_toward",
    "within_limits",
    "tool_yaw",
    "frame_yaw",
    "fold_yaw",
    "q5_for_heading",
]

JOINT_NAMES = ("q1", "q2", "q3", "q4", "q5")
N_JOINTS = 5
# Slack for limit and reach tests: keeps a target that sits exactly on a limit (the report's
# home pose is on the stretched-arm singularity) from failing by a rounding error.
_TOL = 1e-9
_PI = math.pi
_HALF_PI = 0.5 * math.pi
_SCALARS = (float, int, np.float64, np.float32)
_TWO_PI = 2.0 * math.pi
_isfinite, _hypot, _sqrt, _atan2, _remainder = math.isfinite, math.hypot, math.sqrt, math.atan2, math.remainder


class UnreachableError(ValueError):
    """The target cannot be reached by the top-down tool within the arm's geometry or limits."""


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _deg(values) -> tuple[float, ...]:
    return tuple(math.radians(v) for v in values)


@dataclass(frozen=True)
class ArmSpec:
    """Geometry and limits of the arm.

    :param d1: height of joint 2 above the table (m)
    :param d2: upper-arm length, joint 2 to joint 3 (m)
    :param d3: forearm length, joint 3 to joint 4 (m)
    :param d4: wrist length, joint 4 to joint 5 (m)
    :param d5: joint 5 to the tool tip (suction cup face) (m)
    :param q_min: lower joint limits q1..q5 (rad)
    :param q_max: upper joint limits q1..q5 (rad)
    :param velocity_limits: joint speed limits of the servos (rad/s)
    :param effort_limits: joint torque limits of the servos (N m)
    """

    d1: float = 0.15
    d2: float = 0.20
    d3: float = 0.25
    d4: float = 0.10
    d5: float = 0.05
    q_min: tuple[float, ...] = field(default=_deg((-90, 0, -135, -135, -90)))
    q_max: tuple[float, ...] = field(default=_deg((90, 120, -15, -15, 90)))
    velocity_limits: tuple[float, ...] = (2.0, 2.0, 2.0, 3.0, 3.0)
    effort_limits: tuple[float, ...] = (20.0, 40.0, 20.0, 8.0, 4.0)

    def __post_init__(self) -> None:
        for name in ("d1", "d2", "d3", "d4", "d5"):
            value = getattr(self, name)
            if not (_is_real(value) and math.isfinite(value) and value > 0):
                raise ValueError(f"ArmSpec.{name} must be a finite length > 0 m, got {value!r}")
            object.__setattr__(self, name, float(value))
        for name in ("q_min", "q_max", "velocity_limits", "effort_limits"):
            value = tuple(float(v) for v in getattr(self, name))
            if len(value) != N_JOINTS or not all(math.isfinite(v) for v in value):
                raise ValueError(f"ArmSpec.{name} must be 5 finite numbers, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        for i, (lo, hi) in enumerate(zip(self.q_min, self.q_max, strict=True)):
            if not lo < hi:
                raise ValueError(
                    f"ArmSpec joint {JOINT_NAMES[i]}: q_min {math.degrees(lo):.3f} deg must be below "
                    f"q_max {math.degrees(hi):.3f} deg"
                )
            if lo < -math.pi - _TOL or hi > math.pi + _TOL:
                raise ValueError(
                    f"ArmSpec joint {JOINT_NAMES[i]}: limits [{math.degrees(lo):.3f}, {math.degrees(hi):.3f}] "
                    "deg must lie within [-180, 180] deg"
                )
        for name in ("velocity_limits", "effort_limits"):
            if not all(v > 0 for v in getattr(self, name)):
                raise ValueError(f"ArmSpec.{name} must all be > 0, got {getattr(self, name)!r}")
        # Derived constants of the single-target IK, which is timed in microseconds.
        bounds = tuple(b for lo, hi in zip(self.q_min, self.q_max, strict=True) for b in (lo - _TOL, hi + _TOL))
        object.__setattr__(self, "_ik_bounds", bounds)
        object.__setattr__(self, "_ik_consts", (
            self.d4 + self.d5 - self.d1, self.d2 * self.d2 + self.d3 * self.d3, 2.0 * self.d2 * self.d3))
        # ... and of the single-configuration forward kinematics, which runs every step: per DH row
        # (a, cos alpha, sin alpha, -sin alpha d, cos alpha d, theta offset), as _dh_transform snaps them.
        rows = []
        for a, alpha, d, offset in dh_table(self).tolist():
            ca, sa = round(math.cos(alpha), 15), round(math.sin(alpha), 15)
            rows.append((a, ca, sa, -sa * d, ca * d, offset))
        object.__setattr__(self, "_fk_rows", tuple(rows))

    @classmethod
    def table2(cls) -> ArmSpec:
        """The variant with the joint limits printed in the report's Table 2 (q3, q4 down to -150 deg)."""
        return cls(q_min=_deg((-90, 0, -150, -150, -90)), q_max=_deg((90, 120, -15, -15, 90)))

    @property
    def lengths(self) -> tuple[float, float, float, float, float]:
        return (self.d1, self.d2, self.d3, self.d4, self.d5)

    @property
    def limits(self) -> np.ndarray:
        """Joint limits as a (5, 2) array of [min, max] (rad)."""
        return np.array([self.q_min, self.q_max]).T


def dh_table(spec: ArmSpec | None = None) -> np.ndarray:
    """The modified-DH table as data: one row ``(a_{i-1}, alpha_{i-1}, d_i, theta_offset_i)`` per
    frame 1..5 and E; ``theta_i = q_i + theta_offset_i`` (frame E has no joint).

    :return: array of shape (6, 4), metres and radians
    """
    s = spec or DEFAULT_SPEC
    half = math.pi / 2
    return np.array(
        [
            [0.0, 0.0, s.d1, half],
            [0.0, half, 0.0, 0.0],
            [s.d2, 0.0, 0.0, 0.0],
            [s.d3, 0.0, 0.0, half],
            [0.0, half, s.d4, 0.0],
            [0.0, math.pi, -s.d5, 0.0],
        ]
    )


DEFAULT_SPEC = ArmSpec()  # after dh_table, which making one calls


def _as_joint_array(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.ndim == 0 or q.shape[-1] != N_JOINTS:
        raise ValueError(f"joint angles must have shape (..., 5), got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise ValueError(f"joint angles must be finite, got {q[~np.all(np.isfinite(q), axis=-1)][:1]}")
    return q


def _dh_transform(a: float, alpha: float, d: float, theta: np.ndarray) -> np.ndarray:
    """``Dx(a) Rx(alpha) Dz(d) Rz(theta)`` for a batch of theta: shape theta.shape + (4, 4)."""
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    # Snap the exact right angles of the table so that zero entries stay exactly zero.
    ca, sa = round(ca, 15), round(sa, 15)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, 0] = ct
    T[..., 0, 1] = -st
    T[..., 0, 3] = a
    T[..., 1, 0] = st * ca
    T[..., 1, 1] = ct * ca
    T[..., 1, 2] = -sa
    T[..., 1, 3] = -sa * d
    T[..., 2, 0] = st * sa
    T[..., 2, 1] = ct * sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = ca * d
    T[..., 3, 3] = 1.0
    return T


def chain_frames(q, spec: ArmSpec | None = None) -> np.ndarray:
    """Every frame of the chain in frame {0}: {0}, {1}, ..., {5}, {E}.

    :param q: joint angles, shape (..., 5) (rad)
    :return: transforms of shape (..., 7, 4, 4); index 0 is the identity (the base frame)
    """
    q = _as_joint_array(q)
    table = dh_table(spec)
    batch = q.shape[:-1]
    frames = np.empty(batch + (7, 4, 4))
    frames[..., 0, :, :] = np.eye(4)
    theta = np.concatenate([q, np.zeros(batch + (1,))], axis=-1) + table[:, 3]
    current = frames[..., 0, :, :]
    for i, (a, alpha, d, _) in enumerate(table):
        current = current @ _dh_transform(a, alpha, d, theta[..., i])
        frames[..., i + 1, :, :] = current
    return frames


def forward_kinematics(q, spec: ArmSpec | None = None) -> np.ndarray:
    """Tool transform: frame {E} in frame {0}.

    One configuration (an array of shape (5,)) takes a scalar path, as :func:`inverse_kinematics`
    does: the same operations and matrix products as the batched path, on DH matrices built from
    Python floats, so the same result to the last bit without numpy's per-call overhead (the
    environment runs it every step).

    :param q: joint angles, shape (..., 5) (rad)
    :param spec: the arm; default ``ArmSpec()``
    :return: homogeneous transforms of shape (..., 4, 4)
    """
    if type(q) is np.ndarray and q.shape == (N_JOINTS,) and q.dtype == np.float64:
        return _fk_single(q.tolist(), spec or DEFAULT_SPEC)
    return chain_frames(q, spec)[..., -1, :, :]


def _fk_single(q: list[float], s: ArmSpec) -> np.ndarray:
    """:func:`forward_kinematics` of one configuration, ``q`` a list of 5 floats."""
    if not all(_isfinite(v) for v in q):
        raise ValueError(f"joint angles must be finite, got {np.array(q)}")
    current = np.eye(4)
    cos, sin = math.cos, math.sin
    for (a, ca, sa, y, z, offset), qi in zip(s._fk_rows, [*q, 0.0], strict=True):
        theta = qi + offset
        ct, st = cos(theta), sin(theta)
        current = current @ np.array([[ct, -st, 0.0, a], [st * ca, ct * ca, -sa, y],
                                      [st * sa, ct * sa, ca, z], [0.0, 0.0, 0.0, 1.0]])
    return current


def fold_yaw(angle):
    """Wrap an angle into [-pi/2, pi/2]: a Jenga block is symmetric under a half turn about the vertical."""
    return angle - np.pi * np.round(np.asarray(angle) / np.pi)


def _wrap_pi(angle):
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def tool_yaw(q) -> np.ndarray:
    """Heading of the top-down tool's x axis about the vertical, ``psi = 90 deg + q1 - q5``,
    wrapped to [-pi, pi). Exact when ``q2 + q3 + q4 = -90 deg`` (tool pointing down); for any
    other pose use :func:`frame_yaw` of its forward kinematics.

    :param q: joint angles, shape (..., 5) (rad)
    """
    q = _as_joint_array(q)
    return _wrap_pi(np.pi / 2 + q[..., 0] - q[..., 4])


def frame_yaw(transform) -> float | np.ndarray:
    """Heading about the vertical of a frame's x axis, ``atan2(R[1, 0], R[0, 0])``, in [-pi, pi].

    Unlike :func:`tool_yaw` it holds for any pose, tilted or not (it is the heading of the x axis
    projected on the table).

    :param transform: homogeneous transform(s) or rotation matrices, shape (..., 4, 4) or (..., 3, 3)
    :return: a float for one transform (``math.atan2``: the environment's per-step path), else an
        array of shape (...) (``numpy.arctan2``, which may differ from it in the last bit) (rad)
    """
    T = np.asarray(transform, dtype=float)
    if T.ndim < 2 or T.shape[-2:] not in ((4, 4), (3, 3)):
        raise ValueError(f"frame_yaw needs transforms of shape (..., 4, 4) or (..., 3, 3), got shape {T.shape}")
    if T.ndim == 2:
        return _atan2(float(T[1, 0]), float(T[0, 0]))
    return np.arctan2(T[..., 1, 0], T[..., 0, 0])


def q5_for_heading(q1: float, yaw: float, spec: ArmSpec | None = None) -> float:
    """The q5 that turns the top-down tool to heading ``yaw`` at base angle ``q1``, clipped to q5's limits.

    ``q5 = 90 deg + q1 - yaw`` wrapped to [-pi, pi] and not folded by a half turn: the heading is
    the tool's own (a caller that may use a block's symmetry folds ``yaw`` itself). A heading that
    needs q5 beyond a limit gets the limit, so the tool turns as far as it can.

    :param q1: base joint angle (rad)
    :param yaw: wanted tool heading about the vertical (rad)
    :param spec: the arm; default ``ArmSpec()``
    :return: q5 (rad)
    """
    s = spec or DEFAULT_SPEC
    q5 = _remainder(_HALF_PI + q1 - yaw, _TWO_PI)
    return min(max(q5, s.q_min[4]), s.q_max[4])


def within_limits(q, spec: ArmSpec | None = None, tol: float = _TOL) -> np.ndarray | bool:
    """Whether each configuration lies within the joint limits (inclusive, with ``tol`` rad slack).

    :param q: joint angles, shape (..., 5) (rad)
    :return: bool, or bool array of shape q.shape[:-1]
    """
    q = _as_joint_array(q)
    s = spec or DEFAULT_SPEC
    ok = np.all((q >= np.asarray(s.q_min) - tol) & (q <= np.asarray(s.q_max) + tol), axis=-1)
    return bool(ok) if ok.ndim == 0 else ok


def _limit_violation(q: np.ndarray, s: ArmSpec) -> str | None:
    """Describe the first joint out of its limits, or None."""
    for i in range(N_JOINTS):
        lo, hi = s.q_min[i], s.q_max[i]
        if q[i] < lo - _TOL or q[i] > hi + _TOL:
            return (
                f"{JOINT_NAMES[i]} = {math.degrees(q[i]):.3f} deg is outside its limits "
                f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg"
            )
    return None


Elbow = Literal["down", "up"]


def inverse_kinematics(
    position,
    yaw=0.0,
    elbow: Elbow = "down",
    spec: ArmSpec | None = None,
    check_limits: bool = True,
    fold: bool = True,
) -> np.ndarray:
    """Analytic inverse kinematics of the top-down tool (the report's section 3).

    The tool points straight down (``q2 + q3 + q4 = -90 deg``) with its tip at ``position``
    and its x axis at heading ``yaw`` about the vertical.

    :param position: tool-tip target(s) in frame {0}, shape (3,) or (..., 3) (m)
    :param yaw: heading of the tool about the vertical (rad), broadcastable to the batch;
        ``None`` keeps ``q5 = 0`` as the report does (the heading then follows q1)
    :param elbow: ``"down"`` (q3 < 0, the only manifold within the default limits) or ``"up"``
    :param spec: the arm; default ``ArmSpec()``
    :param check_limits: raise ``UnreachableError`` when a solution leaves the joint limits
    :param fold: use the block's half-turn symmetry to bring q5 into [-90, 90] deg; the tool's
        heading may then differ from ``yaw`` by 180 deg
    :return: joint angles, shape (5,) or (..., 5) (rad)
    :raises UnreachableError: target out of reach, or outside the joint limits
    :raises ValueError: NaN/inf or wrongly shaped input, unknown elbow
    """
    if elbow != "down" and elbow != "up":
        raise ValueError(f"elbow must be 'down' or 'up', got {elbow!r}")
    s = spec or DEFAULT_SPEC
    # A single target takes a scalar path: numpy's per-call overhead would dominate it.
    kind = type(position)
    if kind is np.ndarray:
        single = position.shape == (3,)
    else:
        single = (
            (kind is tuple or kind is list)
            and len(position) == 3
            and type(position[0]) in _SCALARS
            and type(position[1]) in _SCALARS
            and type(position[2]) in _SCALARS
        )
    if not (single and (yaw is None or type(yaw) in _SCALARS)):
        return _ik_batch(position, yaw, elbow == "down", s, check_limits, fold)

    x, y, z = position
    x, y, z = float(x), float(y), float(z)
    if not (_isfinite(x) and _isfinite(y) and _isfinite(z)) or (yaw is not None and not _isfinite(yaw)):
        raise ValueError(f"IK target and yaw must be finite, got ({x}, {y}, {z}), yaw {yaw}")
    h_offset, d_sq, d_prod = s._ik_consts
    r = _hypot(x, y)
    h = z + h_offset  # wrist height above joint 2
    c3 = (r * r + h * h - d_sq) / d_prod
    if c3 > 1.0:
        if c3 > 1.0 + _TOL:
            raise UnreachableError(_reach_message((x, y, z), r, h, s))
        c3 = 1.0
    elif c3 < -1.0:
        if c3 < -1.0 - _TOL:
            raise UnreachableError(_reach_message((x, y, z), r, h, s))
        c3 = -1.0
    s3 = -_sqrt(1.0 - c3 * c3) if elbow == "down" else _sqrt(1.0 - c3 * c3)
    q1 = _atan2(-x, y)
    q3 = _atan2(s3, c3)
    q2 = _atan2(h, r) - _atan2(s.d3 * s3, s.d2 + s.d3 * c3)
    q4 = -_HALF_PI - q2 - q3
    if yaw is None:
        q5 = 0.0
    else:
        q5 = _HALF_PI + q1 - yaw
        q5 = _remainder(q5, _PI) if fold else _remainder(q5, _TWO_PI)
    if check_limits:
        L = s._ik_bounds
        if not (L[0] <= q1 <= L[1] and L[2] <= q2 <= L[3] and L[4] <= q3 <= L[5]
                and L[6] <= q4 <= L[7] and L[8] <= q5 <= L[9]):
            problem = _limit_violation((q1, q2, q3, q4, q5), s)
            raise UnreachableError(f"IK target ({x:.4f}, {y:.4f}, {z:.4f}) m, elbow {elbow}: {problem}")
    return np.array((q1, q2, q3, q4, q5))


def inverse_kinematics_toward(start, end, spec: ArmSpec | None = None, bisections: int = 12) -> np.ndarray | None:
    """Top-down inverse kinematics (``yaw=None``, q5 = 0) of ``end``, or, when it is out of reach, of the
    last reachable point on the straight segment from ``start`` (found by ``bisections`` halvings: 2^-12
    of the segment by default, under 0.01 mm for a control step).

    A step toward an unreachable target then still moves as far as the arm can, instead of not at
    all: the cartesian action mode and the scripted expert's joint mode both step this way.

    :param start: tool-tip position the step starts from, shape (3,) (m)
    :param end: tool-tip position it asks for, shape (3,) (m)
    :return: joint angles, shape (5,) (rad); None when ``start`` itself is out of reach
    """
    spec = spec or DEFAULT_SPEC

    def solve(position):
        try:
            return inverse_kinematics(position, None, spec=spec)
        except UnreachableError:
            return None

    q = solve(end)
    if q is not None:
        return q
    best = solve(start)
    if best is None:
        return None
    lo, hi = 0.0, 1.0
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        q = solve(start + mid * (end - start))
        if q is None:
            hi = mid
        else:
            lo, best = mid, q
    return best


def _reach_message(p, r: float, h: float, s: ArmSpec) -> str:
    dist = math.hypot(r, h)
    return (
        f"IK target ({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m is out of reach: the wrist is {dist:.4f} m "
        f"from joint 2, reachable range [{abs(s.d2 - s.d3):.4f}, {s.d2 + s.d3:.4f}] m"
    )


def _ik_batch(position, yaw, down: bool, s: ArmSpec, check_limits: bool, fold: bool) -> np.ndarray:
    p = np.asarray(position, dtype=float)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"IK target must have shape (3,) or (..., 3), got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        bad = p.reshape(-1, 3)[~np.all(np.isfinite(p.reshape(-1, 3)), axis=-1)][0]
        raise ValueError(f"IK target must be finite, got {bad}")
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    if yaw is not None:
        yaw = np.asarray(yaw, dtype=float)
        if not np.all(np.isfinite(yaw)):
            raise ValueError("IK yaw must be finite")
        try:
            yaw = np.broadcast_to(yaw, x.shape)
        except ValueError:
            raise ValueError(f"IK yaw of shape {yaw.shape} does not broadcast to the batch {x.shape}") from None
    h_offset, d_sq, d_prod = s._ik_consts
    r = np.hypot(x, y)
    h = z + h_offset
    c3 = (r * r + h * h - d_sq) / d_prod
    bad = np.abs(c3) > 1.0 + _TOL
    if np.any(bad):
        i = np.unravel_index(np.argmax(bad), bad.shape)
        raise UnreachableError(
            f"{int(bad.sum())} of {bad.size} targets out of reach; first: "
            + _reach_message(p[i], float(r[i]), float(h[i]), s)
        )
    c3 = np.clip(c3, -1.0, 1.0)
    s3 = np.sqrt(1.0 - c3 * c3)
    if down:
        s3 = -s3
    q = np.empty(x.shape + (N_JOINTS,))
    q[..., 0] = np.arctan2(-x, y)
    q[..., 2] = np.arctan2(s3, c3)
    q[..., 1] = np.arctan2(h, r) - np.arctan2(s.d3 * s3, s.d2 + s.d3 * c3)
    q[..., 3] = -0.5 * np.pi - q[..., 1] - q[..., 2]
    if yaw is None:
        q[..., 4] = 0.0
    else:
        q5 = 0.5 * np.pi + q[..., 0] - yaw
        q[..., 4] = fold_yaw(q5) if fold else _wrap_pi(q5)
    if check_limits:
        ok = within_limits(q, s)
        if not np.all(ok):
            i = np.unravel_index(np.argmin(ok), np.shape(ok))
            problem = _limit_violation(q[i], s)
            raise UnreachableError(
                f"{int(np.size(ok) - np.sum(ok))} of {np.size(ok)} targets outside the joint limits; first: "
                f"target ({p[i][0]:.4f}, {p[i][1]:.4f}, {p[i][2]:.4f}) m, elbow "
                f"{'down' if down else 'up'}: {problem}"
            )
    return q
