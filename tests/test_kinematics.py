"""Tests of jenga_gym.kinematics against independent facts.

References used here never come from the code under test: the DH table and the closed form
of docs/report_errata.md, the report's numeric matrices and vertex IK tables (with the errata
of docs/report_errata.md applied), and a plain re-implementation of the modified-DH product.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from jenga_gym.kinematics import (
    JOINT_NAMES,
    ArmSpec,
    UnreachableError,
    chain_frames,
    dh_table,
    fold_yaw,
    forward_kinematics,
    frame_yaw,
    inverse_kinematics,
    inverse_kinematics_toward,
    q5_for_heading,
    tool_yaw,
    within_limits,
)
from jenga_gym.success import yaw_error

DEG = math.pi / 180.0
D1, D2, D3, D4, D5 = 0.15, 0.20, 0.25, 0.10, 0.05
DEFAULT_MIN_DEG = (-90.0, 0.0, -135.0, -135.0, -90.0)
DEFAULT_MAX_DEG = (90.0, 120.0, -15.0, -15.0, 90.0)


# --------------------------------------------------------------------------- references


def rad(*degrees):
    return np.radians(np.array(degrees, dtype=float))


def rz(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def wrap_to(angle, period):
    """Wrap into [-period/2, period/2)."""
    return (np.asarray(angle) + period / 2) % period - period / 2


def closed_form_position(q, lengths=(D1, D2, D3, D4, D5)):
    """docs/report_errata.md: p = (-rho s1, rho c1, d1 + d2 s2 + d3 s23 + (d4 + d5) s234)."""
    d1, d2, d3, d4, d5 = lengths
    q = np.asarray(q, dtype=float)
    q1, q2, q3, q4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    rho = d2 * np.cos(q2) + d3 * np.cos(q2 + q3) + (d4 + d5) * np.cos(q2 + q3 + q4)
    z = d1 + d2 * np.sin(q2) + d3 * np.sin(q2 + q3) + (d4 + d5) * np.sin(q2 + q3 + q4)
    return np.stack([-rho * np.sin(q1), rho * np.cos(q1), z], axis=-1)


def _dx(a):
    T = np.eye(4)
    T[0, 3] = a
    return T


def _dz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T


def _rx(t):
    T = np.eye(4)
    T[1:3, 1:3] = [[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]]
    return T


def _rz4(t):
    T = np.eye(4)
    T[:3, :3] = rz(t)
    return T


def reference_chain(q, lengths=(D1, D2, D3, D4, D5)):
    """Modified DH, T_i = Dx(a) Rx(alpha) Dz(d) Rz(theta), straight from docs/report_errata.md's table."""
    d1, d2, d3, d4, d5 = lengths
    q1, q2, q3, q4, q5 = (float(v) for v in q)
    rows = [
        (0.0, 0.0, d1, q1 + math.pi / 2),
        (0.0, math.pi / 2, 0.0, q2),
        (d2, 0.0, 0.0, q3),
        (d3, 0.0, 0.0, q4 + math.pi / 2),
        (0.0, math.pi / 2, d4, q5),
        (0.0, math.pi, -d5, 0.0),
    ]
    frames = [np.eye(4)]
    for a, alpha, d, theta in rows:
        frames.append(frames[-1] @ _dx(a) @ _rx(alpha) @ _dz(d) @ _rz4(theta))
    return np.array(frames)


def sample_topdown(rng, n, spec=None):
    """Configurations within the limits with the tool pointing down (q4 = -90 deg - q2 - q3)."""
    spec = spec or ArmSpec()
    lo, hi = np.array(spec.q_min), np.array(spec.q_max)
    q = rng.uniform(lo, hi, size=(n, 5))
    q[:, 3] = -math.pi / 2 - q[:, 1] - q[:, 2]
    keep = np.all((q >= lo) & (q <= hi), axis=1)
    return q[keep]


def heading(T):
    return np.arctan2(T[..., 1, 0], T[..., 0, 0])


@pytest.fixture
def rng():
    return np.random.default_rng(20240531)


# --------------------------------------------------------------------------- ArmSpec


def test_armspec_default_lengths():
    s = ArmSpec()
    assert (s.d1, s.d2, s.d3, s.d4, s.d5) == (0.15, 0.20, 0.25, 0.10, 0.05)
    assert s.lengths == (0.15, 0.20, 0.25, 0.10, 0.05)
    # Stretched reach d2 + d3 = 0.45 m (errata 1: not 0.35 m).
    assert s.d2 + s.d3 == pytest.approx(0.45)


def test_armspec_default_limits():
    s = ArmSpec()
    assert len(s.q_min) == len(s.q_max) == 5
    np.testing.assert_allclose(np.degrees(s.q_min), DEFAULT_MIN_DEG, atol=1e-12)
    np.testing.assert_allclose(np.degrees(s.q_max), DEFAULT_MAX_DEG, atol=1e-12)
    assert s.limits.shape == (5, 2)
    np.testing.assert_allclose(np.degrees(s.limits), np.array([DEFAULT_MIN_DEG, DEFAULT_MAX_DEG]).T, atol=1e-12)
    assert JOINT_NAMES == ("q1", "q2", "q3", "q4", "q5")


def test_armspec_table2_variant():
    s = ArmSpec.table2()
    np.testing.assert_allclose(np.degrees(s.q_min), (-90, 0, -150, -150, -90), atol=1e-12)
    np.testing.assert_allclose(np.degrees(s.q_max), DEFAULT_MAX_DEG, atol=1e-12)
    # Table 2's lengths are a misprint (errata 1): the variant keeps the resolved lengths.
    assert s.lengths == (0.15, 0.20, 0.25, 0.10, 0.05)


def test_armspec_is_frozen():
    s = ArmSpec()
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.d1 = 0.3  # type: ignore[misc]


def test_armspec_custom_values_kept():
    s = ArmSpec(d2=0.3, q_min=rad(-10, 0, -100, -100, -10), q_max=rad(10, 90, -20, -20, 10))
    assert s.d2 == 0.3
    np.testing.assert_allclose(np.degrees(s.q_min), (-10, 0, -100, -100, -10))
    assert isinstance(s.q_min, tuple) and all(isinstance(v, float) for v in s.q_min)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"d2": -0.2}, ["d2", "-0.2"]),
        ({"d1": 0.0}, ["d1", "0.0"]),
        ({"d3": float("nan")}, ["d3", "nan"]),
        ({"d4": float("inf")}, ["d4", "inf"]),
        ({"d5": -1}, ["d5", "-1"]),
    ],
)
def test_armspec_rejects_bad_lengths(kwargs, words):
    with pytest.raises(ValueError) as info:
        ArmSpec(**kwargs)
    for word in words:
        assert word in str(info.value)


def test_armspec_rejects_empty_joint_range():
    q_min = list(rad(*DEFAULT_MIN_DEG))
    q_min[2] = -15 * DEG  # equal to q3's max
    with pytest.raises(ValueError) as info:
        ArmSpec(q_min=tuple(q_min))
    msg = str(info.value)
    assert "q3" in msg and "-15" in msg


def test_armspec_rejects_inverted_joint_range():
    q_max = list(rad(*DEFAULT_MAX_DEG))
    q_max[1] = -10 * DEG  # q2: [0, -10]
    with pytest.raises(ValueError) as info:
        ArmSpec(q_max=tuple(q_max))
    msg = str(info.value)
    assert "q2" in msg and "-10" in msg and "0.000" in msg


@pytest.mark.parametrize("field_name, n", [("q_min", 4), ("q_max", 6), ("q_min", 0)])
def test_armspec_rejects_wrong_number_of_limits(field_name, n):
    values = tuple(np.zeros(n))
    with pytest.raises(ValueError) as info:
        ArmSpec(**{field_name: values})
    msg = str(info.value)
    assert field_name in msg and "5" in msg


def test_armspec_rejects_nan_limit():
    q_min = list(rad(*DEFAULT_MIN_DEG))
    q_min[0] = float("nan")
    with pytest.raises(ValueError, match="q_min"):
        ArmSpec(q_min=tuple(q_min))


# --------------------------------------------------------------------------- dh_table


def test_dh_table_values():
    t = dh_table()
    assert t.shape == (6, 4)
    h = math.pi / 2
    expected = np.array(
        [
            [0, 0, D1, h],
            [0, h, 0, 0],
            [D2, 0, 0, 0],
            [D3, 0, 0, h],
            [0, h, D4, 0],
            [0, math.pi, -D5, 0],  # frame E: -d5 (errata 2, not -d6)
        ]
    )
    np.testing.assert_allclose(t, expected, atol=1e-15)


def test_dh_table_follows_spec():
    t = dh_table(ArmSpec(d1=0.11, d2=0.22, d3=0.33, d4=0.044, d5=0.055))
    np.testing.assert_allclose(t[:, 0], [0, 0, 0.22, 0.33, 0, 0])
    np.testing.assert_allclose(t[:, 2], [0.11, 0, 0, 0, 0.044, -0.055])


# --------------------------------------------------------------------------- forward kinematics


def test_fk_zero_configuration():
    T = forward_kinematics(np.zeros(5))
    expected = np.array([[0, -1, 0, 0], [0, 0, -1, 0.6], [1, 0, 0, 0.15], [0, 0, 0, 1]])
    np.testing.assert_allclose(T, expected, atol=1e-12)


def test_fk_configuration_1():
    T = forward_kinematics(rad(30, 0, 0, -90, 0))
    np.testing.assert_allclose(T[:3, 3], (-0.225, 0.389711, 0.0), atol=1e-6)
    # Exactly: (-(d2 + d3) sin 30, (d2 + d3) cos 30, d1 - d4 - d5) (errata 4).
    np.testing.assert_allclose(T[:3, 3], (-0.45 * 0.5, 0.45 * math.sqrt(3) / 2, 0.0), atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], rz(120 * DEG), atol=1e-12)
    np.testing.assert_allclose(T[3], (0, 0, 0, 1), atol=0)


def test_fk_configuration_2():
    T = forward_kinematics(rad(0, 45, -90, -45, 90))
    np.testing.assert_allclose(T[:3, :3], np.eye(3), atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], (0.0, 0.318198, -0.035355), atol=1e-6)
    r = math.sqrt(0.5)
    np.testing.assert_allclose(T[:3, 3], (0.0, (D2 + D3) * r, D1 + (D2 - D3) * r - D4 - D5), atol=1e-12)


def test_fk_home_configuration():
    T = forward_kinematics(rad(0, 0, 0, -90, 0))
    np.testing.assert_allclose(T[:3, 3], (0.0, 0.45, 0.0), atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], rz(90 * DEG), atol=1e-12)


def test_fk_matches_closed_form_at_random_configurations(rng):
    q = rng.uniform(-math.pi, math.pi, size=(3000, 5))
    p = forward_kinematics(q)[:, :3, 3]
    np.testing.assert_allclose(p, closed_form_position(q), rtol=0, atol=1e-12)


def test_fk_closed_form_with_other_lengths(rng):
    lengths = (0.11, 0.31, 0.17, 0.07, 0.03)
    spec = ArmSpec(*lengths)
    q = rng.uniform(-math.pi, math.pi, size=(500, 5))
    p = forward_kinematics(q, spec)[:, :3, 3]
    np.testing.assert_allclose(p, closed_form_position(q, lengths), rtol=0, atol=1e-12)
    # ... and the default spec gives something else: the lengths are really used.
    assert np.abs(forward_kinematics(q)[:, :3, 3] - p).max() > 1e-2


def test_fk_matches_reference_dh_product(rng):
    for q in rng.uniform(-math.pi, math.pi, size=(50, 5)):
        np.testing.assert_allclose(forward_kinematics(q), reference_chain(q)[-1], rtol=0, atol=1e-12)


def test_fk_symbolic_entries_of_errata_3(rng):
    q = rng.uniform(-math.pi, math.pi, size=(500, 5))
    T = forward_kinematics(q)
    s1, c1 = np.sin(q[:, 0]), np.cos(q[:, 0])
    s5, c5 = np.sin(q[:, 4]), np.cos(q[:, 4])
    q234 = q[:, 1] + q[:, 2] + q[:, 3]
    np.testing.assert_allclose(T[:, 1, 1], -s1 * c5 - c1 * np.sin(q234) * s5, atol=1e-12)
    np.testing.assert_allclose(T[:, 2, 1], np.cos(q234) * s5, atol=1e-12)
    np.testing.assert_allclose(T[:, 2, 2], -np.sin(q234), atol=1e-12)


def test_fk_topdown_rotation_is_rz_of_heading(rng):
    q = sample_topdown(rng, 500)
    T = forward_kinematics(q)
    for Ti, qi in zip(T, q, strict=True):
        np.testing.assert_allclose(Ti[:3, :3], rz(math.pi / 2 + qi[0] - qi[4]), atol=1e-12)


def test_fk_rotations_orthonormal(rng):
    q = rng.uniform(-2 * math.pi, 2 * math.pi, size=(1000, 5))
    F = chain_frames(q)
    R = F[..., :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    np.testing.assert_array_equal(F[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], F[..., 3, :].shape))


@pytest.mark.parametrize("batch", [(), (7,), (3, 4), (2, 3, 2)])
def test_fk_vectorised_equals_loop(rng, batch):
    q = rng.uniform(-math.pi, math.pi, size=batch + (5,))
    T = forward_kinematics(q)
    assert T.shape == batch + (4, 4)
    flat = q.reshape(-1, 5)
    looped = np.array([forward_kinematics(qi) for qi in flat]).reshape(batch + (4, 4))
    np.testing.assert_array_equal(T, looped)
    np.testing.assert_allclose(T[..., :3, 3], closed_form_position(q), atol=1e-12)


def test_fk_accepts_lists_and_tuples():
    q = [0.1, 0.5, -1.0, -0.7, 0.2]
    np.testing.assert_array_equal(forward_kinematics(q), forward_kinematics(tuple(q)))
    np.testing.assert_array_equal(forward_kinematics(q), forward_kinematics(np.array(q)))


@pytest.mark.parametrize("q", [np.zeros(4), np.zeros(6), np.zeros((3, 4)), 0.0])
def test_fk_rejects_wrong_shape(q):
    with pytest.raises(ValueError, match="shape"):
        forward_kinematics(q)


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_fk_rejects_non_finite(bad):
    q = np.zeros((2, 5))
    q[1, 2] = bad
    with pytest.raises(ValueError, match="finite"):
        forward_kinematics(q)


@pytest.mark.parametrize("batch", [(), (5,), (2, 3)])
def test_chain_frames_shape_base_and_tool(rng, batch):
    q = rng.uniform(-math.pi, math.pi, size=batch + (5,))
    F = chain_frames(q)
    assert F.shape == batch + (7, 4, 4)
    np.testing.assert_array_equal(F[..., 0, :, :], np.broadcast_to(np.eye(4), batch + (4, 4)))
    np.testing.assert_array_equal(F[..., -1, :, :], forward_kinematics(q))


def test_chain_frames_match_reference_chain(rng):
    for q in rng.uniform(-math.pi, math.pi, size=(30, 5)):
        np.testing.assert_allclose(chain_frames(q), reference_chain(q), rtol=0, atol=1e-12)


def test_chain_frames_joint_origins_and_axes(rng):
    q = rng.uniform(-math.pi, math.pi, size=(300, 5))
    F = chain_frames(q)
    q1, q2, q3, q4 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    u = np.stack([-np.sin(q1), np.cos(q1), np.zeros_like(q1)], axis=-1)  # arm plane, horizontal
    up = np.array([0.0, 0.0, 1.0])

    def planar(dist, angle):
        return dist * np.cos(angle)[:, None] * u + dist * np.sin(angle)[:, None] * up

    shoulder = np.broadcast_to([0.0, 0.0, D1], (len(q), 3))
    elbow = shoulder + planar(D2, q2)
    wrist = elbow + planar(D3, q2 + q3)
    joint5 = wrist + planar(D4, q2 + q3 + q4)
    tip = joint5 + planar(D5, q2 + q3 + q4)
    for k, expected in [(1, shoulder), (2, shoulder), (3, elbow), (4, wrist), (5, joint5), (6, tip)]:
        np.testing.assert_allclose(F[:, k, :3, 3], expected, atol=1e-12, err_msg=f"frame {k}")
    # Joint 1 turns about the vertical; joints 2-4 about the horizontal normal of the arm plane.
    np.testing.assert_allclose(F[:, 1, :3, 2], np.broadcast_to(up, (len(q), 3)), atol=1e-12)
    for k in (2, 3, 4):
        z = F[:, k, :3, 2]
        np.testing.assert_allclose(z[:, 2], 0.0, atol=1e-12)
        np.testing.assert_allclose(np.sum(z * u, axis=-1), 0.0, atol=1e-12)


# --------------------------------------------------------------------------- inverse kinematics

# The report's vertex IK tables (section 3.3) with errata 6 applied (degrees; q5 = 0).
VERTICES = [
    (0.0, 0.25, 0.0),
    (0.0, 0.325, 0.0),
    (0.075, 0.25, 0.0),
    (0.075, 0.325, 0.0),
    (0.0, 0.25, 0.27),
    (0.0, 0.325, 0.27),
    (0.075, 0.25, 0.27),
    (0.075, 0.325, 0.27),
]
VERTEX_DOWN = [
    (0, 66.4218, -113.5782, -42.8436),
    (0, 50.2512, -88.2092, -52.0420),
    (-16.6992, 64.0868, -110.1055, -43.9813),
    (-12.9946, 48.3016, -84.9802, -53.3214),
    (0, 87.1127, -70.7919, -106.3208),
    (0, 62.3238, -40.5138, -111.8100),
    (-16.6992, 83.8738, -67.3407, -106.5331),
    (-12.9946, 58.6445, -35.2641, -113.3805),
]
VERTEX_UP = [
    (0, -66.4218, 113.5782, -137.1564),
    (0, -50.2512, 88.2092, -127.9580),
    (-16.6992, -64.0868, 110.1055, -136.0187),
    (-12.9946, -48.3016, 84.9802, -126.6786),
    (0, 7.2925, 70.7919, -168.0844),
    (0, 17.1137, 40.5138, -147.6275),
    (-16.6992, 8.0666, 67.3407, -165.4073),
    (-12.9946, 19.3354, 35.2641, -144.5994),
]


@pytest.mark.parametrize("i", range(8))
def test_ik_report_vertices_elbow_down(i):
    q = inverse_kinematics(VERTICES[i], yaw=None)
    np.testing.assert_allclose(np.degrees(q[:4]), VERTEX_DOWN[i], atol=1e-3)
    assert q[4] == 0.0
    assert within_limits(q)


@pytest.mark.parametrize("i", range(8))
def test_ik_report_vertices_elbow_up(i):
    q = inverse_kinematics(VERTICES[i], yaw=None, elbow="up", check_limits=False)
    np.testing.assert_allclose(np.degrees(q[:4]), VERTEX_UP[i], atol=1e-3)
    assert q[4] == 0.0
    assert not within_limits(q)


def test_ik_report_vertices_batched():
    q = inverse_kinematics(np.array(VERTICES), yaw=None)
    np.testing.assert_allclose(np.degrees(q[:, :4]), VERTEX_DOWN, atol=1e-3)
    q = inverse_kinematics(np.array(VERTICES), yaw=None, elbow="up", check_limits=False)
    np.testing.assert_allclose(np.degrees(q[:, :4]), VERTEX_UP, atol=1e-3)


@pytest.mark.parametrize("i", range(8))
def test_ik_report_vertices_elbow_up_infeasible(i):
    # Errata 7: v1..v4 fail on q2 < 0; v5..v8 on q3 > -15 deg (and q4 < -135 deg).
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics(VERTICES[i], yaw=None, elbow="up")
    msg = str(info.value)
    if i < 4:
        assert "q2" in msg
    else:
        assert "q3" in msg or "q4" in msg


def test_ik_configuration_2():
    q = inverse_kinematics((0.0, 0.318198, -0.035355), yaw=None)
    np.testing.assert_allclose(np.degrees(q), (0, 45, -90, -45, 0), atol=1e-3)
    # With the exact position, and the yaw of configuration 2's tool (heading 0), q5 = 90 deg.
    p = forward_kinematics(rad(0, 45, -90, -45, 90))[:3, 3]
    np.testing.assert_allclose(inverse_kinematics(p, yaw=0.0), rad(0, 45, -90, -45, 90), atol=1e-9)


def test_ik_configuration_1_on_singularity():
    # Errata 5: q1 is 30 deg for configuration 1; q3 = 0 is outside the limits.
    p = (-0.45 * 0.5, 0.45 * math.sqrt(3) / 2, 0.0)
    q = inverse_kinematics(p, yaw=None, check_limits=False)
    assert np.all(np.isfinite(q))
    np.testing.assert_allclose(np.degrees(q), (30, 0, 0, -90, 0), atol=1e-5)
    with pytest.raises(UnreachableError, match="q3"):
        inverse_kinematics(p, yaw=None)


@pytest.mark.parametrize("elbow", ["down", "up"])
@pytest.mark.parametrize(
    "position",
    [
        (0.0, 0.45, 0.0),
        [0.0, 0.45, 0.0],
        np.array([0.0, 0.45, 0.0]),
        np.array([[0.0, 0.45, 0.0]]),
        "fk",
    ],
    ids=["tuple", "list", "array", "batch", "fk"],
)
def test_ik_home_on_stretched_singularity(position, elbow):
    if isinstance(position, str):
        position = forward_kinematics(rad(0, 0, 0, -90, 0))[:3, 3]
    q = np.asarray(inverse_kinematics(position, yaw=None, elbow=elbow, check_limits=False))
    assert np.all(np.isfinite(q))
    np.testing.assert_allclose(q.reshape(5), rad(0, 0, 0, -90, 0), atol=1e-6)


def test_ik_home_just_past_rounding_is_clamped():
    # A target a few ulps beyond the stretched reach must not push acos out of its domain.
    for scale in (1 + 1e-15, 1 + 4e-16, 1 - 1e-15):
        p = (0.0, 0.45 * scale, 0.0)
        q = inverse_kinematics(p, yaw=None, check_limits=False)
        assert np.all(np.isfinite(q))
        np.testing.assert_allclose(q, rad(0, 0, 0, -90, 0), atol=1e-6)
        qb = inverse_kinematics(np.array([p, p]), yaw=None, check_limits=False)
        assert np.all(np.isfinite(qb))


def test_ik_home_within_limits_raises_on_q3():
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics((0.0, 0.45, 0.0))
    assert "q3" in str(info.value)


def test_ik_round_trip_batched_fold(rng):
    q_true = sample_topdown(rng, 8000)
    assert len(q_true) > 3000
    p = forward_kinematics(q_true)[:, :3, 3]
    yaw = rng.uniform(-2 * math.pi, 2 * math.pi, size=len(p))
    q = inverse_kinematics(p, yaw)
    assert q.shape == (len(p), 5)
    T = forward_kinematics(q)
    np.testing.assert_allclose(T[:, :3, 3], p, rtol=0, atol=1e-9)
    np.testing.assert_allclose(T[:, 2, 2], 1.0, atol=1e-12)  # pointing down: z_E = +z_0
    np.testing.assert_allclose(wrap_to(heading(T) - yaw, math.pi), 0.0, atol=1e-9)
    np.testing.assert_allclose(q[:, 1] + q[:, 2] + q[:, 3], -math.pi / 2, atol=1e-12)
    # Within the limits only the elbow-down manifold is feasible: the sampled q1..q4 come back.
    np.testing.assert_allclose(q[:, :4], q_true[:, :4], atol=1e-7)
    assert np.all(np.abs(q[:, 4]) <= math.pi / 2 + 1e-12)
    assert np.all(within_limits(q))


def test_ik_round_trip_batched_no_fold(rng):
    q_true = sample_topdown(rng, 4000)
    p = forward_kinematics(q_true)[:, :3, 3]
    yaw = rng.uniform(-2 * math.pi, 2 * math.pi, size=len(p))
    q = inverse_kinematics(p, yaw, fold=False, check_limits=False)
    T = forward_kinematics(q)
    np.testing.assert_allclose(T[:, :3, 3], p, rtol=0, atol=1e-9)
    np.testing.assert_allclose(wrap_to(heading(T) - yaw, 2 * math.pi), 0.0, atol=1e-9)
    np.testing.assert_allclose(T[:, :3, :3], np.array([rz(y) for y in yaw]), atol=1e-9)
    assert np.all((q[:, 4] >= -math.pi) & (q[:, 4] < math.pi))


def test_ik_round_trip_single_path(rng):
    q_true = sample_topdown(rng, 2500)
    p = forward_kinematics(q_true)[:, :3, 3]
    yaw = rng.uniform(-math.pi, math.pi, size=len(p))
    q = np.array([inverse_kinematics(tuple(float(v) for v in pi), float(yi)) for pi, yi in zip(p, yaw, strict=True)])
    T = forward_kinematics(q)
    np.testing.assert_allclose(T[:, :3, 3], p, rtol=0, atol=1e-9)
    np.testing.assert_allclose(wrap_to(heading(T) - yaw, math.pi), 0.0, atol=1e-9)
    np.testing.assert_allclose(q[:, 1] + q[:, 2] + q[:, 3], -math.pi / 2, atol=1e-12)
    np.testing.assert_allclose(q[:, :4], q_true[:, :4], atol=1e-7)
    q_nf = np.array([inverse_kinematics(list(pi), float(yi), fold=False, check_limits=False)
                     for pi, yi in zip(p[:500], yaw[:500], strict=True)])
    np.testing.assert_allclose(wrap_to(heading(forward_kinematics(q_nf)) - yaw[:500], 2 * math.pi), 0.0, atol=1e-9)


def test_ik_fold_false_out_of_q5_range_raises():
    # Heading 180 deg at q1 = 0 needs q5 = -90 deg ... heading -100 deg needs q5 = 190 -> -170 deg.
    with pytest.raises(UnreachableError, match="q5"):
        inverse_kinematics((0.0, 0.3, 0.05), yaw=-100 * DEG, fold=False)
    q = inverse_kinematics((0.0, 0.3, 0.05), yaw=-100 * DEG, fold=True)
    np.testing.assert_allclose(q[4], 10 * DEG, atol=1e-12)


def test_ik_elbow_up_recovers_positive_q3(rng):
    q_true = rng.uniform(-math.pi, math.pi, size=(6000, 5))
    q_true[:, 1] = rng.uniform(-math.pi / 2, math.pi / 2, size=len(q_true))
    q_true[:, 2] = rng.uniform(0.05, math.pi - 0.05, size=len(q_true))
    q_true[:, 3] = -math.pi / 2 - q_true[:, 1] - q_true[:, 2]
    q_true[:, 0] = rng.uniform(-math.pi / 2, math.pi / 2, size=len(q_true))
    rho = D2 * np.cos(q_true[:, 1]) + D3 * np.cos(q_true[:, 1] + q_true[:, 2])
    q_true = q_true[rho > 0.02]  # IK takes the branch with the arm in front of joint 1
    assert len(q_true) > 1000
    p = forward_kinematics(q_true)[:, :3, 3]
    yaw = tool_yaw(q_true)
    q = inverse_kinematics(p, yaw, elbow="up", check_limits=False, fold=False)
    assert np.all(q[:, 2] > 0)
    np.testing.assert_allclose(wrap_to(q - q_true, 2 * math.pi), 0.0, atol=1e-7)
    np.testing.assert_allclose(forward_kinematics(q), forward_kinematics(q_true), atol=1e-9)
    # The single path agrees.
    for pi, yi, qi in zip(p[:300], yaw[:300], q_true[:300], strict=True):
        qs = inverse_kinematics(tuple(pi.tolist()), float(yi), elbow="up", check_limits=False, fold=False)
        np.testing.assert_allclose(wrap_to(qs - qi, 2 * math.pi), 0.0, atol=1e-7)


def test_ik_both_elbows_reach_the_same_pose(rng):
    q_true = sample_topdown(rng, 1000)
    p = forward_kinematics(q_true)[:, :3, 3]
    down = inverse_kinematics(p, 0.3)
    up = inverse_kinematics(p, 0.3, elbow="up", check_limits=False)
    np.testing.assert_allclose(up[:, 2], -down[:, 2], atol=1e-12)
    np.testing.assert_allclose(up[:, 0], down[:, 0], atol=0)
    np.testing.assert_allclose(up[:, 4], down[:, 4], atol=0)
    np.testing.assert_allclose(forward_kinematics(up), forward_kinematics(down), atol=1e-9)


def _targets(rng, n=200):
    q = sample_topdown(rng, 4 * n)[:n]
    return forward_kinematics(q)[:, :3, 3], rng.uniform(-math.pi, math.pi, size=len(q))


def test_ik_single_forms_agree_exactly(rng):
    p, yaw = _targets(rng)
    for pi, yi in zip(p, yaw, strict=True):
        t = tuple(float(v) for v in pi)
        a = inverse_kinematics(t, float(yi))
        b = inverse_kinematics(list(t), float(yi))
        c = inverse_kinematics(np.array(t), float(yi))
        d = inverse_kinematics(np.array(t), np.float64(yi))
        assert a.shape == (5,)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)
        np.testing.assert_array_equal(a, d)


def test_ik_batched_forms_agree_exactly(rng):
    p, yaw = _targets(rng, 120)
    flat = inverse_kinematics(p, yaw)
    assert flat.shape == (120, 5)
    grid = inverse_kinematics(p.reshape(4, 30, 3), yaw.reshape(4, 30))
    assert grid.shape == (4, 30, 5)
    np.testing.assert_array_equal(grid.reshape(120, 5), flat)
    nested = inverse_kinematics(p.tolist(), yaw.tolist())
    np.testing.assert_array_equal(nested, flat)


def test_ik_single_and_batched_paths_agree_closely(rng):
    p, yaw = _targets(rng, 1000)
    batch = inverse_kinematics(p, yaw)
    single = np.array([inverse_kinematics(tuple(pi.tolist()), float(yi)) for pi, yi in zip(p, yaw, strict=True)])
    np.testing.assert_allclose(single, batch, rtol=0, atol=1e-12)
    batch = inverse_kinematics(p, None, elbow="up", check_limits=False)
    single = np.array([inverse_kinematics(tuple(pi.tolist()), None, elbow="up", check_limits=False) for pi in p])
    np.testing.assert_allclose(single, batch, rtol=0, atol=1e-12)


def test_ik_yaw_broadcasting(rng):
    p, yaw = _targets(rng, 24)
    scalar = inverse_kinematics(p, 0.4)
    np.testing.assert_array_equal(scalar, inverse_kinematics(p, np.full(len(p), 0.4)))
    np.testing.assert_array_equal(scalar[:, :4], inverse_kinematics(p, yaw)[:, :4])
    # per target
    per = inverse_kinematics(p, yaw)
    np.testing.assert_allclose(wrap_to(heading(forward_kinematics(per)) - yaw, math.pi), 0.0, atol=1e-9)
    # (a, b, 3) with yaw (b,) broadcast along the leading axis, and with yaw (a, b)
    grid_p = p.reshape(4, 6, 3)
    by_col = inverse_kinematics(grid_p, yaw[:6])
    expected = np.broadcast_to(yaw[:6], (4, 6))
    np.testing.assert_allclose(wrap_to(heading(forward_kinematics(by_col)) - expected, math.pi), 0.0, atol=1e-9)
    full = inverse_kinematics(grid_p, yaw.reshape(4, 6))
    np.testing.assert_array_equal(full.reshape(24, 5), per)
    # 0-d array yaw on a single target
    one = inverse_kinematics(p[0], np.array(yaw[0]))
    np.testing.assert_allclose(one, per[0], atol=1e-12)


def test_ik_yaw_shape_mismatch_raises(rng):
    p, _ = _targets(rng, 5)
    with pytest.raises(ValueError, match="yaw"):
        inverse_kinematics(p, np.zeros(4))


def test_ik_yaw_none_gives_q5_zero(rng):
    p, _ = _targets(rng, 50)
    q = inverse_kinematics(p, None)
    np.testing.assert_array_equal(q[:, 4], 0.0)
    for pi in p[:10]:
        assert inverse_kinematics(tuple(pi.tolist()), None)[4] == 0.0
    # with q5 = 0 the heading follows q1: psi = 90 deg + q1
    np.testing.assert_allclose(
        wrap_to(heading(forward_kinematics(q)) - (math.pi / 2 + q[:, 0]), 2 * math.pi), 0.0, atol=1e-9
    )


def test_ik_fold_keeps_q5_within_90_degrees(rng):
    p, _ = _targets(rng, 400)
    yaw = rng.uniform(-4 * math.pi, 4 * math.pi, size=len(p))
    q = inverse_kinematics(p, yaw, fold=True)
    assert np.all(np.abs(q[:, 4]) <= math.pi / 2 + 1e-12)
    for pi, yi in zip(p[:100], yaw[:100], strict=True):
        assert abs(inverse_kinematics(tuple(pi.tolist()), float(yi))[4]) <= math.pi / 2 + 1e-12


# --------------------------------------------------------------------------- unreachable and bad input


def test_unreachable_is_value_error():
    assert issubclass(UnreachableError, ValueError)


@pytest.mark.parametrize("as_batch", [False, True])
def test_ik_too_far(as_batch):
    target = (0.0, 0.8, 0.0)
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics(np.array([target]) if as_batch else target)
    msg = str(info.value)
    assert "0.8000" in msg and "reach" in msg
    assert "0.4500" in msg  # the reachable range's upper end d2 + d3


@pytest.mark.parametrize("as_batch", [False, True])
def test_ik_too_close_to_joint_2(as_batch):
    # Wrist 0.02 m from joint 2; the arm cannot fold tighter than |d3 - d2| = 0.05 m.
    target = (0.0, 0.02, 0.0)
    for check in (True, False):
        with pytest.raises(UnreachableError) as info:
            inverse_kinematics(np.array([target]) if as_batch else target, check_limits=check)
        msg = str(info.value)
        assert "0.0200" in msg and "0.0500" in msg


def test_ik_too_far_even_without_limit_check():
    with pytest.raises(UnreachableError):
        inverse_kinematics((0.3, 0.5, 0.2), check_limits=False)


@pytest.mark.parametrize("target", [(0.0, -0.3, 0.0), (0.05, -0.3, 0.05), (-0.1, -0.2, 0.1), (0.3, -0.01, 0.05)])
def test_ik_behind_the_base(target):
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics(target)
    msg = str(info.value)
    assert "q1" in msg
    assert f"{target[1]:.4f}" in msg
    q = inverse_kinematics(target, check_limits=False)
    assert not within_limits(q)
    assert abs(q[0]) > math.pi / 2
    np.testing.assert_allclose(forward_kinematics(q)[:3, 3], target, atol=1e-9)


def test_ik_below_limits():
    target = (0.0, 0.3, -0.3)
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics(target)
    msg = str(info.value)
    assert "(0.0000, 0.3000, -0.3000)" in msg and "q2" in msg
    q = inverse_kinematics(target, check_limits=False)
    assert q[1] < 0
    np.testing.assert_allclose(forward_kinematics(q)[:3, 3], target, atol=1e-9)


def test_ik_batch_with_one_target_out_of_reach():
    good = forward_kinematics(rad(0, 60, -100, -50, 0))[:3, 3]
    p = np.array([good, good, (0.0, 0.8, 0.0)])
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics(p)
    msg = str(info.value)
    assert "1 of 3" in msg and "0.8000" in msg


def test_ik_batch_with_targets_outside_limits():
    good = forward_kinematics(rad(10, 60, -100, -50, 0))[:3, 3]
    p = np.array([good, (0.0, -0.3, 0.0), good, (0.0, 0.3, -0.3)])
    with pytest.raises(UnreachableError) as info:
        inverse_kinematics(p)
    msg = str(info.value)
    assert "2 of 4" in msg and "q1" in msg
    q = inverse_kinematics(p, check_limits=False)
    assert within_limits(q).tolist() == [True, False, True, False]
    np.testing.assert_allclose(forward_kinematics(q)[:, :3, 3], p, atol=1e-9)


@pytest.mark.parametrize(
    "position, yaw",
    [
        ((float("nan"), 0.3, 0.1), 0.0),
        ((0.0, float("inf"), 0.1), 0.0),
        ((0.0, 0.3, 0.1), float("nan")),
        ((0.0, 0.3, 0.1), float("-inf")),
        (np.array([(0.0, 0.3, 0.1), (0.0, float("nan"), 0.1)]), 0.0),
        (np.array([(0.0, 0.3, 0.1), (0.0, 0.3, 0.1)]), np.array([0.0, float("nan")])),
        (np.array([0.0, 0.3, float("inf")]), 0.0),
    ],
)
@pytest.mark.parametrize("check_limits", [True, False])
def test_ik_rejects_non_finite(position, yaw, check_limits):
    with pytest.raises(ValueError) as info:
        inverse_kinematics(position, yaw, check_limits=check_limits)
    assert not isinstance(info.value, UnreachableError)
    msg = str(info.value)
    assert "finite" in msg
    # The message says what was not finite: the target or the yaw.
    assert ("yaw" in msg) if np.all(np.isfinite(position)) else ("target" in msg)


@pytest.mark.parametrize(
    "position",
    [np.zeros(2), np.zeros(4), np.zeros((3, 2)), (0.0, 0.3), [0.0, 0.3, 0.1, 0.0], np.float64(0.3)],
    ids=["(2,)", "(4,)", "(3,2)", "tuple2", "list4", "scalar"],
)
def test_ik_rejects_wrong_shapes(position):
    with pytest.raises(ValueError) as info:
        inverse_kinematics(position)
    assert not isinstance(info.value, UnreachableError)
    assert "shape" in str(info.value)


def test_ik_rejects_unknown_elbow():
    with pytest.raises(ValueError) as info:
        inverse_kinematics((0.0, 0.3, 0.1), elbow="sideways")  # type: ignore[arg-type]
    assert "sideways" in str(info.value) and "elbow" in str(info.value)


def test_ik_never_returns_nan(rng):
    n = 1500
    random_box = rng.uniform([-0.6, -0.6, -0.5], [0.6, 0.6, 0.7], size=(n, 3))
    # Targets whose wrist lies on (or a few ulps around) the shells |d2 +- d3| from joint 2.
    shells = []
    for radius in (D2 + D3, D3 - D2):
        for _ in range(150):
            a, b = rng.uniform(-math.pi, math.pi, size=2)
            r_wrist = radius * (1 + rng.choice([-3e-16, 0.0, 2e-16, 1e-12, -1e-12, 2e-9]))
            r, h = abs(r_wrist * math.cos(b)), r_wrist * math.sin(b)
            shells.append((-r * math.sin(a), r * math.cos(a), h + D1 - D4 - D5))
    targets = np.vstack([random_box, np.array(shells), np.zeros((1, 3)), [[0.0, 0.0, D1 - D4 - D5]]])
    yaws = rng.uniform(-math.pi, math.pi, size=len(targets))
    counts = {"ok": 0, "unreachable": 0}
    for elbow in ("down", "up"):
        for check in (True, False):
            for t, y in zip(targets, yaws, strict=True):
                for form in (tuple(t.tolist()), t[None, :]):
                    try:
                        q = inverse_kinematics(form, float(y), elbow=elbow, check_limits=check)
                    except UnreachableError:
                        counts["unreachable"] += 1
                        continue
                    counts["ok"] += 1
                    assert np.all(np.isfinite(q)), (t, elbow, check)
                    if not check:
                        np.testing.assert_allclose(forward_kinematics(q.reshape(5))[:3, 3], t, atol=1e-6)
    assert counts["ok"] > 500 and counts["unreachable"] > 500


# --------------------------------------------------------------------------- within_limits, tool_yaw, fold_yaw


def test_within_limits_scalar_returns_bool():
    inside = within_limits(rad(0, 60, -90, -60, 0))
    assert inside is True
    outside = within_limits(rad(0, 60, -10, -60, 0))
    assert outside is False


def test_within_limits_boundaries_inclusive():
    lo, hi = rad(*DEFAULT_MIN_DEG), rad(*DEFAULT_MAX_DEG)
    assert within_limits(lo) is True
    assert within_limits(hi) is True
    for j in range(5):
        for bound, step in ((lo, -1e-6), (hi, 1e-6)):
            q = (lo + hi) / 2
            q[j] = bound[j] + step
            assert within_limits(q) is False, JOINT_NAMES[j]
            q[j] = bound[j]
            assert within_limits(q) is True, JOINT_NAMES[j]


def test_within_limits_batch_returns_bool_array(rng):
    lo, hi = rad(*DEFAULT_MIN_DEG), rad(*DEFAULT_MAX_DEG)
    q = rng.uniform(lo - 0.3, hi + 0.3, size=(3, 4, 5))
    ok = within_limits(q)
    assert isinstance(ok, np.ndarray) and ok.dtype == bool and ok.shape == (3, 4)
    expected = np.all((q >= lo) & (q <= hi), axis=-1)
    np.testing.assert_array_equal(ok, expected)
    assert within_limits(q.reshape(12, 5)).shape == (12,)


def test_within_limits_uses_spec():
    q = rad(0, 60, -140, -40, 0)
    assert within_limits(q) is False
    assert within_limits(q, ArmSpec.table2()) is True


def test_tool_yaw_formula(rng):
    q = rng.uniform(-2 * math.pi, 2 * math.pi, size=(2000, 5))
    psi = tool_yaw(q)
    assert psi.shape == (2000,)
    assert np.all((psi >= -math.pi) & (psi < math.pi))
    np.testing.assert_allclose(wrap_to(psi - (math.pi / 2 + q[:, 0] - q[:, 4]), 2 * math.pi), 0.0, atol=1e-12)
    assert float(tool_yaw(rad(30, 0, 0, -90, 0))) == pytest.approx(120 * DEG)
    assert float(tool_yaw(rad(0, 45, -90, -45, 90))) == pytest.approx(0.0, abs=1e-15)
    assert float(tool_yaw(rad(90, 0, 0, -90, 0))) == pytest.approx(-math.pi)  # 180 deg wraps to -180


def test_tool_yaw_matches_fk_heading_top_down(rng):
    q = sample_topdown(rng, 3000)
    T = forward_kinematics(q)
    np.testing.assert_allclose(wrap_to(tool_yaw(q) - heading(T), 2 * math.pi), 0.0, atol=1e-12)


def test_fold_yaw_values():
    cases = [
        (0.0, 0.0),
        (math.pi, 0.0),
        (-math.pi, 0.0),
        (3 * math.pi / 4, -math.pi / 4),
        (-3 * math.pi / 4, math.pi / 4),
        (2.5 * math.pi, 0.5 * math.pi),
        (1.2, 1.2),
        (-1.2, -1.2),
        (7.0, 7.0 - 2 * math.pi),
    ]
    for angle, expected in cases:
        assert float(fold_yaw(angle)) == pytest.approx(expected, abs=1e-12), angle
    assert abs(float(fold_yaw(math.pi / 2))) == pytest.approx(math.pi / 2)


def test_fold_yaw_range_and_congruence(rng):
    a = rng.uniform(-20, 20, size=(50, 40))
    f = fold_yaw(a)
    assert f.shape == a.shape
    assert np.all(np.abs(f) <= math.pi / 2 + 1e-12)
    k = (a - f) / math.pi
    np.testing.assert_allclose(k, np.round(k), atol=1e-9)


def test_yaw_error_is_the_folded_difference(rng):
    a, b = rng.uniform(-10, 10, size=(2, 500))
    err = yaw_error(a, b)
    assert np.all((err >= 0) & (err <= math.pi / 2 + 1e-12))
    np.testing.assert_array_equal(err, np.abs(fold_yaw(a - b)))
    # A half turn is no error; a quarter turn the largest.
    assert float(yaw_error(0.3 + math.pi, 0.3)) == pytest.approx(0.0, abs=1e-12)
    assert float(yaw_error(0.3 + math.pi / 2, 0.3)) == pytest.approx(math.pi / 2)


# --------------------------------------------------------------------------- frame_yaw, q5_for_heading


def test_frame_yaw_of_rotations_about_the_vertical(rng):
    for psi in rng.uniform(-math.pi, math.pi, 50):
        T = np.eye(4)
        T[:3, :3] = rz(psi)
        yaw = frame_yaw(T)
        assert isinstance(yaw, float) and yaw == pytest.approx(psi, abs=1e-12)
        assert frame_yaw(T[:3, :3]) == yaw


def test_frame_yaw_matches_tool_yaw_top_down_and_batches(rng):
    q = sample_topdown(rng, 500)
    T = forward_kinematics(q)
    batch = frame_yaw(T)
    assert isinstance(batch, np.ndarray) and batch.shape == (len(q),)
    np.testing.assert_allclose(wrap_to(batch - tool_yaw(q), 2 * math.pi), 0.0, atol=1e-12)
    # One transform takes math.atan2, a batch numpy's: they may differ in the last bit only.
    np.testing.assert_allclose(batch[:20], [frame_yaw(t) for t in T[:20]], rtol=0, atol=1e-15)


def test_frame_yaw_of_a_tilted_tool_is_its_projected_x_axis(rng):
    # Off the top-down manifold the closed form 90 + q1 - q5 no longer holds; the projection does.
    q = rng.uniform(np.array(ArmSpec().q_min), np.array(ArmSpec().q_max), size=(200, 5))
    T = forward_kinematics(q)
    x_axis = T[:, :3, 0]
    np.testing.assert_allclose(np.cos(frame_yaw(T)) * np.hypot(x_axis[:, 0], x_axis[:, 1]), x_axis[:, 0], atol=1e-12)
    assert np.abs(wrap_to(frame_yaw(T) - tool_yaw(q), 2 * math.pi)).max() > 0.1


@pytest.mark.parametrize("shape", [(4,), (4, 3), (2, 2)])
def test_frame_yaw_rejects_other_shapes(shape):
    with pytest.raises(ValueError, match="frame_yaw needs transforms"):
        frame_yaw(np.zeros(shape))


def test_q5_for_heading_turns_the_tool_to_the_heading(rng):
    spec = ArmSpec()
    for target in sample_topdown(rng, 200):
        yaw = float(rng.uniform(-math.pi, math.pi))
        q = target.copy()
        q[4] = q5_for_heading(q[0], yaw, spec)
        assert spec.q_min[4] <= q[4] <= spec.q_max[4]
        reached = frame_yaw(forward_kinematics(q, spec))
        wanted_q5 = math.remainder(math.pi / 2 + q[0] - yaw, 2 * math.pi)
        if spec.q_min[4] <= wanted_q5 <= spec.q_max[4]:
            assert math.remainder(reached - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
        else:  # beyond a limit: as far as q5 goes, not folded by a half turn
            assert q[4] in (spec.q_min[4], spec.q_max[4])
            assert abs(q[4] - wanted_q5) < math.pi


def test_q5_for_heading_values_and_spec_limits():
    # Heading 90 deg + q1 needs q5 = 0; q1 = 0, heading 0 needs q5 = 90 deg (on the limit).
    assert q5_for_heading(0.3, math.pi / 2 + 0.3) == pytest.approx(0.0, abs=1e-15)
    assert q5_for_heading(0.0, 0.0) == pytest.approx(math.pi / 2)
    # Heading -100 deg needs q5 = 190 deg = -170 deg: beyond -90, so clipped to -90 (not folded to 10).
    assert q5_for_heading(0.0, math.radians(-100)) == pytest.approx(-math.pi / 2)
    narrow = dataclasses.replace(ArmSpec(), q_min=rad(-90, 0, -135, -135, -30), q_max=rad(90, 120, -15, -15, 30))
    assert q5_for_heading(0.0, 0.0, narrow) == pytest.approx(math.radians(30))
    assert q5_for_heading(0.0, math.pi, narrow) == pytest.approx(math.radians(-30))
    assert q5_for_heading(0.0, math.radians(80), narrow) == pytest.approx(math.radians(10))


@pytest.mark.parametrize("value", [np.float32(0.2), np.int64(1)], ids=["float32", "int64"])
def test_armspec_accepts_numpy_scalar_lengths(value):
    assert ArmSpec(d2=value).d2 == pytest.approx(float(value), rel=1e-6)


def test_ik_toward_stops_at_the_edge_of_reach():
    start = np.array([0.04, 0.32, 0.30])  # over the tower's top, just under the highest reach there
    np.testing.assert_array_equal(inverse_kinematics_toward(start, start + [0.0, 0.0, -0.01]),
                                  inverse_kinematics(start + [0.0, 0.0, -0.01], None))  # reachable: the end
    end = start + np.array([0.0, 0.0, 0.05])
    with pytest.raises(UnreachableError):
        inverse_kinematics(end, None)
    q = inverse_kinematics_toward(start, end)
    reached = forward_kinematics(q)[:3, 3]
    along = (reached - start) / (end - start)[2]
    np.testing.assert_allclose(along[:2], 0.0, atol=1e-12)  # on the segment
    assert 0.0 < along[2] < 1.0
    with pytest.raises(UnreachableError):  # and at its edge: 2^-12 of the segment further is out of reach
        inverse_kinematics(start + (along[2] + 2.0**-11) * (end - start), None)
    assert inverse_kinematics_toward(np.array([0.0, 0.8, 0.0]), end) is None  # the start out of reach
