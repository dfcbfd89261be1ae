"""Tests of jenga_gym.tower against docs/physics.md (the tower) and the report's tower vertices."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from jenga_gym.kinematics import ArmSpec, forward_kinematics, inverse_kinematics, within_limits
from jenga_gym.tower import BlockSpec, TowerLayout

LENGTH, WIDTH, HEIGHT = 0.075, 0.025, 0.015
FOOTPRINT = (0.0, 0.075, 0.25, 0.325)  # the report's vertices v1..v8
MARGIN_DEG = 24.0


# --------------------------------------------------------------------------- helpers


def corners(center_xy, yaw, length=LENGTH, width=WIDTH):
    """The 4 corners (4, 2) of a block's footprint with its long axis at heading ``yaw``."""
    along = np.array([math.cos(yaw), math.sin(yaw)])
    across = np.array([-math.sin(yaw), math.cos(yaw)])
    c = np.asarray(center_xy, dtype=float)[:2]
    signs = ((1, 1), (-1, 1), (-1, -1), (1, -1))
    return np.array([c + sa * length / 2 * along + sb * width / 2 * across for sa, sb in signs])


def sat_overlap(a, b):
    """Separating-axis test of two convex polygons (corners in order).

    :return: the smallest overlap of the projections over all edge normals: > 0 means the
        polygons overlap by that much; <= 0 means they are apart by -value along some axis
    """
    best = math.inf
    for poly in (a, b):
        for i in range(len(poly)):
            edge = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([-edge[1], edge[0]]) / np.hypot(*edge)
            pa, pb = a @ n, b @ n
            best = min(best, min(pa.max(), pb.max()) - max(pa.min(), pb.min()))
    return best


def point_rect_distance(point, center_xy, yaw, length=LENGTH, width=WIDTH):
    d = np.asarray(point) - np.asarray(center_xy)[:2]
    c, s = math.cos(yaw), math.sin(yaw)
    u, v = c * d[0] + s * d[1], -s * d[0] + c * d[1]
    du, dv = max(abs(u) - length / 2, 0.0), max(abs(v) - width / 2, 0.0)
    return math.hypot(du, dv)


def layer_blocks(layout, layer):
    return [layout.slot_pose(layer, i) for i in range(layout.blocks_per_layer)]


# --------------------------------------------------------------------------- BlockSpec


def test_block_defaults():
    b = BlockSpec()
    assert b.size == (0.075, 0.025, 0.015)
    assert (b.length, b.width, b.height) == (0.075, 0.025, 0.015)
    assert b.half_extents == pytest.approx((0.0375, 0.0125, 0.0075), abs=1e-15)
    assert b.density == pytest.approx(600.0)


def test_block_mass():
    b = BlockSpec()
    assert b.mass == pytest.approx(0.075 * 0.025 * 0.015 * 600.0, rel=1e-12)
    assert b.mass * 1000 == pytest.approx(16.9, abs=0.05)  # docs/physics.md: 16.9 g
    assert BlockSpec(density=1200.0).mass == pytest.approx(2 * b.mass, rel=1e-12)
    assert BlockSpec(length=0.15).mass == pytest.approx(2 * b.mass, rel=1e-12)


def test_block_inertia_textbook_values():
    ixx, iyy, izz = BlockSpec().inertia
    # m (b^2 + c^2) / 12 etc. with m = 16.875 g
    assert ixx == pytest.approx(1.1953125e-06, rel=1e-9)
    assert iyy == pytest.approx(8.2265625e-06, rel=1e-9)
    assert izz == pytest.approx(8.7890625e-06, rel=1e-9)
    # long axis along local x: the smallest moment is about x
    assert ixx < iyy < izz


@pytest.mark.parametrize("size", [(0.075, 0.025, 0.015), (0.1, 0.03, 0.05), (0.02, 0.06, 0.04)])
def test_block_inertia_by_integration(size):
    a, b, c = size
    density = 750.0
    n = 4000
    # midpoint rule for the second moments int s^2 ds over [-L/2, L/2]
    def second_moment(L):
        s = (np.arange(n) + 0.5) / n * L - L / 2
        return np.sum(s * s) * (L / n)

    ma, mb, mc = second_moment(a), second_moment(b), second_moment(c)
    ixx = density * (a * mb * c + a * b * mc)
    iyy = density * (ma * b * c + a * b * mc)
    izz = density * (ma * b * c + a * mb * c)
    got = BlockSpec(*size, density=density).inertia
    np.testing.assert_allclose(got, (ixx, iyy, izz), rtol=1e-6)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"length": -0.075}, ["length", "-0.075"]),
        ({"width": 0.0}, ["width", "0.0"]),
        ({"height": float("nan")}, ["height", "nan"]),
        ({"density": float("inf")}, ["density", "inf"]),
        ({"density": -600}, ["density", "-600"]),
    ],
)
def test_block_validation(kwargs, words):
    with pytest.raises(ValueError) as info:
        BlockSpec(**kwargs)
    for word in words:
        assert word in str(info.value)


def test_block_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        BlockSpec().length = 0.1  # type: ignore[misc]


# --------------------------------------------------------------------------- TowerLayout: size and slots


def test_layout_counts_and_height():
    t = TowerLayout()
    assert t.n_layers == 18
    assert t.blocks_per_layer == 3
    assert t.n_blocks == 54
    assert t.height == pytest.approx(0.27, abs=1e-12)  # errata 9: not 0.13 m
    positions, yaws = t.all_slot_poses()
    assert positions.shape == (54, 3) and yaws.shape == (54,)
    assert positions[:, 2].max() == pytest.approx(0.27, abs=1e-12)


def test_layout_centre_and_footprint():
    t = TowerLayout()
    assert t.center == pytest.approx((0.0375, 0.2875))  # errata 9
    np.testing.assert_allclose(t.footprint(), FOOTPRINT, atol=1e-12)
    positions, _ = t.all_slot_poses()
    # every layer is centred on the footprint's centre
    for k in range(18):
        np.testing.assert_allclose(positions[3 * k : 3 * k + 3, :2].mean(axis=0), (0.0375, 0.2875), atol=1e-12)


def test_layout_default_gap_as_recommended():
    t = TowerLayout()
    assert 0.0005 <= t.gap <= 0.001  # docs/physics.md: 0.5 to 1 mm between neighbours
    assert t.pitch == pytest.approx(WIDTH + t.gap, abs=1e-15)


@pytest.mark.parametrize("layer", range(18))
def test_layer_top_face_height(layer):
    t = TowerLayout()
    for i in range(3):
        position, _ = t.slot_pose(layer, i)
        assert position[2] == pytest.approx(0.015 * (layer + 1), abs=1e-12)
        center, _ = t.block_center(layer, i)
        assert center[2] == pytest.approx(0.015 * (layer + 1) - 0.0075, abs=1e-12)


def test_layer_yaw_alternates():
    t = TowerLayout()
    for k in range(18):
        expected = 0.0 if k % 2 == 0 else math.pi / 2
        assert t.layer_yaw(k) == pytest.approx(expected, abs=1e-15)
        for i in range(3):
            assert t.slot_pose(k, i)[1] == pytest.approx(expected, abs=1e-15)
    _, yaws = t.all_slot_poses()
    np.testing.assert_allclose(np.abs(np.diff(yaws[::3])), math.pi / 2, atol=1e-15)


def test_layer_yaw_follows_first_layer_yaw():
    t = TowerLayout(first_layer_yaw=0.3)
    assert t.layer_yaw(0) == pytest.approx(0.3)
    assert t.layer_yaw(1) == pytest.approx(0.3 + math.pi / 2)
    assert t.layer_yaw(2) == pytest.approx(0.3)


@pytest.mark.parametrize("gap", [0.0, 0.0005, 0.0008, 0.001, 0.005])
@pytest.mark.parametrize("first_layer_yaw", [0.0, 0.3])
def test_neighbours_pitch_and_no_overlap(gap, first_layer_yaw):
    t = TowerLayout(gap=gap, first_layer_yaw=first_layer_yaw)
    assert t.pitch == pytest.approx(0.025 + gap, abs=1e-15)
    for k in range(t.n_layers):
        blocks = layer_blocks(t, k)
        yaw = t.layer_yaw(k)
        along = np.array([math.cos(yaw), math.sin(yaw)])
        rects = [corners(p, y) for p, y in blocks]
        for i in range(2):
            d = blocks[i + 1][0][:2] - blocks[i][0][:2]
            assert np.hypot(*d) == pytest.approx(0.025 + gap, abs=1e-12)
            # side by side across the long axis, not end to end
            assert abs(d @ along) < 1e-12
            # apart by exactly the gap (touching when gap = 0)
            assert sat_overlap(rects[i], rects[i + 1]) == pytest.approx(-gap, abs=1e-12)
        for i in range(3):
            for j in range(i + 1, 3):
                assert sat_overlap(rects[i], rects[j]) <= 1e-12


def test_sat_helper_detects_overlap():
    # The overlap check above can fail: two blocks closer than their width overlap.
    a = corners((0.0, 0.0), 0.0)
    b = corners((0.0, 0.02), 0.0)
    assert sat_overlap(a, b) == pytest.approx(0.005)
    assert sat_overlap(a, corners((0.0, 0.026), 0.0)) == pytest.approx(-0.001)


@pytest.mark.parametrize("gap", [0.0, 0.0008, 0.001, 0.003])
def test_layers_cover_the_footprint_within_the_gap(gap):
    t = TowerLayout(gap=gap)
    x0, x1, y0, y1 = FOOTPRINT
    xs = np.linspace(x0, x1, 31)
    ys = np.linspace(y0, y1, 31)
    for k in range(t.n_layers):
        blocks = layer_blocks(t, k)
        pts = np.vstack([corners(p, y) for p, y in blocks])
        # the layer's extent is the footprint, grown by at most the gap
        assert pts[:, 0].min() == pytest.approx(x0, abs=gap + 1e-12)
        assert pts[:, 0].max() == pytest.approx(x1, abs=gap + 1e-12)
        assert pts[:, 1].min() == pytest.approx(y0, abs=gap + 1e-12)
        assert pts[:, 1].max() == pytest.approx(y1, abs=gap + 1e-12)
        # every point of the footprint is on a block or within the gap of one
        for x in xs:
            for y in ys:
                d = min(point_rect_distance((x, y), p, yaw) for p, yaw in blocks)
                assert d <= gap + 1e-12, (k, x, y)


def test_gap_changes_pitch():
    a, b = TowerLayout(gap=0.0005), TowerLayout(gap=0.001)
    assert a.pitch == pytest.approx(0.0255)
    assert b.pitch == pytest.approx(0.026)
    pa, _ = a.slot_pose(0, 2)
    pb, _ = b.slot_pose(0, 2)
    p0, _ = a.slot_pose(0, 0)
    q0, _ = b.slot_pose(0, 0)
    assert np.hypot(*(pa - p0)[:2]) == pytest.approx(2 * 0.0255, abs=1e-12)
    assert np.hypot(*(pb - q0)[:2]) == pytest.approx(2 * 0.026, abs=1e-12)
    # the middle block does not move
    np.testing.assert_allclose(a.slot_pose(0, 1)[0], b.slot_pose(0, 1)[0], atol=1e-15)


def test_slot_index_and_slot_of_round_trip():
    t = TowerLayout()
    seen = set()
    for k in range(18):
        for i in range(3):
            s = t.slot_index(k, i)
            assert s == 3 * k + i  # build order: layer by layer
            assert t.slot_of(s) == (k, i)
            seen.add(s)
    assert seen == set(range(54))
    assert t.slot_index(np.int64(5), np.int64(2)) == 17
    assert t.slot_of(np.int64(53)) == (17, 2)


def test_all_slot_poses_in_build_order():
    t = TowerLayout()
    positions, yaws = t.all_slot_poses()
    for s in range(54):
        p, y = t.slot_pose(*t.slot_of(s))
        np.testing.assert_array_equal(positions[s], p)
        assert yaws[s] == y
    # bottom to top
    assert np.all(np.diff(positions[:, 2]) >= 0)


@pytest.mark.parametrize("layer", [-1, 18, 100, 2.0, "3"])
def test_bad_layer(layer):
    t = TowerLayout()
    for call in (lambda: t.layer_yaw(layer), lambda: t.slot_pose(layer, 0), lambda: t.slot_index(layer, 0)):
        with pytest.raises(ValueError) as info:
            call()
        msg = str(info.value)
        assert "layer" in msg and repr(layer) in msg and "[0, 17]" in msg


@pytest.mark.parametrize("index", [-1, 3, 1.0])
def test_bad_index(index):
    t = TowerLayout()
    for call in (lambda: t.slot_pose(0, index), lambda: t.slot_index(0, index), lambda: t.block_center(0, index)):
        with pytest.raises(ValueError) as info:
            call()
        msg = str(info.value)
        assert repr(index) in msg and "[0, 2]" in msg


@pytest.mark.parametrize("slot", [-1, 54, 7.0])
def test_bad_slot(slot):
    with pytest.raises(ValueError) as info:
        TowerLayout().slot_of(slot)
    msg = str(info.value)
    assert "slot" in msg and repr(slot) in msg and "[0, 53]" in msg


@pytest.mark.parametrize("gap", [-0.0001, 0.02, float("nan"), float("inf")])
def test_bad_gap(gap):
    with pytest.raises(ValueError) as info:
        TowerLayout(gap=gap)
    msg = str(info.value)
    assert "gap" in msg and repr(gap) in msg


@pytest.mark.parametrize(
    "kwargs, word",
    [({"n_layers": 0}, "n_layers"), ({"blocks_per_layer": 0}, "blocks_per_layer"),
     ({"center": (float("nan"), 0.3)}, "center")],
)
def test_bad_layout_parameters(kwargs, word):
    with pytest.raises(ValueError, match=word):
        TowerLayout(**kwargs)


def test_block_center_half_a_block_below_slot_pose():
    t = TowerLayout()
    for k in range(18):
        for i in range(3):
            top, yaw = t.slot_pose(k, i)
            center, cyaw = t.block_center(k, i)
            np.testing.assert_allclose(center[:2], top[:2], atol=0)
            assert center[2] == pytest.approx(top[2] - HEIGHT / 2, abs=1e-15)
            assert cyaw == yaw
    # block_center does not alter later slot poses
    before = t.slot_pose(3, 1)[0].copy()
    t.block_center(3, 1)
    np.testing.assert_array_equal(t.slot_pose(3, 1)[0], before)


def test_bottom_layer_rests_on_the_table_and_layers_stack():
    t = TowerLayout()
    for k in range(18):
        center, _ = t.block_center(k, 0)
        bottom = center[2] - HEIGHT / 2
        assert bottom == pytest.approx(0.015 * k, abs=1e-12)  # layer k sits on layer k - 1 (or the table)


# --------------------------------------------------------------------------- reachability


def test_all_slots_reachable_top_down_batched():
    t = TowerLayout()
    positions, yaws = t.all_slot_poses()
    q = inverse_kinematics(positions, yaws)  # default limits, raises if any is out
    assert q.shape == (54, 5)
    assert np.all(within_limits(q))
    T = forward_kinematics(q)
    np.testing.assert_allclose(T[:, :3, 3], positions, atol=1e-9)
    np.testing.assert_allclose(T[:, 2, 2], 1.0, atol=1e-12)  # tool pointing down
    heading = np.arctan2(T[:, 1, 0], T[:, 0, 0])
    diff = (heading - yaws + math.pi / 2) % math.pi - math.pi / 2
    np.testing.assert_allclose(diff, 0.0, atol=1e-9)  # the tool's x axis along the block (mod 180 deg)


def test_all_slots_reachable_single_path():
    t = TowerLayout()
    for s in range(t.n_blocks):
        position, yaw = t.slot_pose(*t.slot_of(s))
        q = inverse_kinematics(tuple(position.tolist()), yaw)
        assert within_limits(q)
        np.testing.assert_allclose(forward_kinematics(q)[:3, 3], position, atol=1e-9)


def test_all_slots_have_24_degree_margin_on_q1_to_q4():
    spec = ArmSpec()
    positions, yaws = TowerLayout().all_slot_poses()
    q = inverse_kinematics(positions, yaws)
    lo, hi = np.degrees(spec.q_min), np.degrees(spec.q_max)
    qd = np.degrees(q)
    margin = np.minimum(qd - lo, hi - qd)[:, :4]
    assert margin.min() >= MARGIN_DEG, np.round(margin.min(axis=0), 2)


def test_report_vertices_of_the_footprint_are_reachable():
    t = TowerLayout()
    x0, x1, y0, y1 = t.footprint()
    v = np.array([(x, y, z) for z in (0.0, t.height) for x in (x0, x1) for y in (y0, y1)])
    q = inverse_kinematics(v, None)
    np.testing.assert_allclose(forward_kinematics(q)[:, :3, 3], v, atol=1e-9)


def test_block_accepts_numpy_float32():
    assert BlockSpec(length=np.float32(0.075)).length == pytest.approx(0.075, rel=1e-6)


@pytest.mark.parametrize("yaw", [float("nan"), float("inf")])
def test_bad_first_layer_yaw(yaw):
    with pytest.raises(ValueError, match="first_layer_yaw"):
        TowerLayout(first_layer_yaw=yaw)
