"""The re-derived kinematics report: its numbers, its erratum markers, its CLI and figures.

Expected values are literals from the student kinematics report with the corrections of
docs/report_errata.md, never the module's own output.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from jenga_gym import report
from jenga_gym.report import fk_results, ik_results, report_rows, vertex_results

DEG_TOL = 1e-3  # deg
M_TOL = 1e-6  # m

# Section 3.3 with errata 6 applied: v1 q3 is +-113.5782, elbow-down q4 of v3/v4 negative,
# elbow-up q3 of v7 positive.
CORRECT_DOWN = {
    "v1": (0, 66.4218, -113.5782, -42.8436, 0),
    "v2": (0, 50.2512, -88.2092, -52.0420, 0),
    "v3": (-16.6992, 64.0868, -110.1055, -43.9813, 0),
    "v4": (-12.9946, 48.3016, -84.9802, -53.3214, 0),
    "v5": (0, 87.1127, -70.7919, -106.3208, 0),
    "v6": (0, 62.3238, -40.5138, -111.8100, 0),
    "v7": (-16.6992, 83.8738, -67.3407, -106.5331, 0),
    "v8": (-12.9946, 58.6445, -35.2641, -113.3805, 0),
}
CORRECT_UP = {
    "v1": (0, -66.4218, 113.5782, -137.1564, 0),
    "v2": (0, -50.2512, 88.2092, -127.9580, 0),
    "v3": (-16.6992, -64.0868, 110.1055, -136.0187, 0),
    "v4": (-12.9946, -48.3016, 84.9802, -126.6786, 0),
    "v5": (0, 7.2925, 70.7919, -168.0844, 0),
    "v6": (0, 17.1137, 40.5138, -147.6275, 0),
    "v7": (-16.6992, 8.0666, 67.3407, -165.4073, 0),
    "v8": (-12.9946, 19.3354, 35.2641, -144.5994, 0),
}


def _vertex(name: str, elbow: str):
    (vr,) = [v for v in vertex_results() if v.vertex == name and v.elbow == elbow]
    return vr


def _rows_by_key():
    return {(r.section, r.case, r.quantity): r for r in report_rows()}


# --- numbers ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(CORRECT_DOWN))
def test_vertex_elbow_down_solutions(name):
    vr = _vertex(name, "down")
    np.testing.assert_allclose(np.degrees(vr.q), CORRECT_DOWN[name], atol=DEG_TOL)
    assert vr.within_limits, f"{name} elbow down should be within the default limits: {vr.failures}"
    assert vr.failures == ()


@pytest.mark.parametrize("name", sorted(CORRECT_UP))
def test_vertex_elbow_up_solutions(name):
    vr = _vertex(name, "up")
    np.testing.assert_allclose(np.degrees(vr.q), CORRECT_UP[name], atol=DEG_TOL)
    assert not vr.within_limits


def test_elbow_up_failure_reasons_erratum_7():
    for name in ("v1", "v2", "v3", "v4"):
        assert "q2 < 0" in _vertex(name, "up").failures
    for name in ("v5", "v6", "v7", "v8"):
        failures = _vertex(name, "up").failures
        assert not any(f.startswith("q2") for f in failures), failures
        assert "q3 > -15" in failures or "q4 < -135" in failures
        # All four actually break both.
        assert {"q3 > -15", "q4 < -135"} <= set(failures)


def test_vertex_positions_are_the_reports():
    got = {vr.vertex: tuple(vr.position) for vr in vertex_results() if vr.elbow == "down"}
    assert got == {
        "v1": (0, 0.25, 0), "v2": (0, 0.325, 0), "v3": (0.075, 0.25, 0), "v4": (0.075, 0.325, 0),
        "v5": (0, 0.25, 0.27), "v6": (0, 0.325, 0.27), "v7": (0.075, 0.25, 0.27), "v8": (0.075, 0.325, 0.27),
    }


def test_fk_zero_config():
    (fk,) = [f for f in fk_results() if f.name == "zero"]
    expected = np.array([[0, -1, 0, 0], [0, 0, -1, 0.60], [1, 0, 0, 0.15], [0, 0, 0, 1]])
    np.testing.assert_allclose(fk.T, expected, atol=M_TOL)


def test_fk_config1_position_and_rotation_rz120():
    (fk,) = [f for f in fk_results() if f.name == "config1"]
    np.testing.assert_allclose(fk.T[:3, 3], (-0.225, 0.389711, 0.0), atol=M_TOL)
    c, s = math.cos(math.radians(120)), math.sin(math.radians(120))
    np.testing.assert_allclose(fk.T[:3, :3], [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-9)


def test_fk_config2_below_table_identity_rotation():
    (fk,) = [f for f in fk_results() if f.name == "config2"]
    np.testing.assert_allclose(fk.T[:3, 3], (0.0, 0.318198, -0.035355), atol=M_TOL)
    np.testing.assert_allclose(fk.T[:3, :3], np.eye(3), atol=1e-9)
    assert fk.T[2, 3] < 0.0  # erratum 10


def test_ik_of_home_config1_config2():
    by_name = {r.name: r for r in ik_results()}
    np.testing.assert_allclose(np.degrees(by_name["home"].q), (0, 0, 0, -90, 0), atol=DEG_TOL)
    np.testing.assert_allclose(np.degrees(by_name["config1"].q), (30, 0, 0, -90, 0), atol=DEG_TOL)
    np.testing.assert_allclose(np.degrees(by_name["config2"].q), (0, 45, -90, -45, 0), atol=DEG_TOL)
    np.testing.assert_allclose(by_name["home"].position, (0, 0.45, 0), atol=M_TOL)


def test_ik_singular_home_and_config1_are_outside_limits():
    by_name = {r.name: r for r in ik_results()}
    for name in ("home", "config1"):
        assert not by_name[name].within_limits
        assert by_name[name].failures == ("q3 > -15",)
    assert by_name["config2"].within_limits


def test_ik_from_rounded_config1_position_moves_about_0_8_deg():
    # (-0.225, 0.3897, 0): c3 = (r^2 - d2^2 - d3^2) / (2 d2 d3) = 0.99991 -> q3 = -0.7649 deg.
    (r,) = [r for r in ik_results() if r.name == "config1"]
    np.testing.assert_allclose(np.degrees(r.q_from_printed), (30.0007, 0.4249, -0.7649, -89.6601, 0), atol=DEG_TOL)


# --- the REPORTED table and the erratum markers -----------------------------------------------


def test_reported_values_are_kept_as_printed():
    assert report.REPORTED_VERTEX_IK[("v1", "down")][2] == -113.5772
    assert report.REPORTED_VERTEX_IK[("v1", "up")][2] == 113.5772
    assert report.REPORTED_VERTEX_IK[("v3", "down")][3] == 43.9813
    assert report.REPORTED_VERTEX_IK[("v4", "down")][3] == 53.3214
    assert report.REPORTED_VERTEX_IK[("v7", "up")][2] == -67.3407
    assert report.REPORTED_IK["home"]["q_out_deg"][0] == 30.0
    assert report.REPORTED_IK["config1"]["q_out_deg"][0] == 0
    assert report.REPORTED_IK["config1"]["p"] == (-0.225, 0.3897, 0.0)
    assert report.REPORTED_IK["config2"]["p"] == (0.0, 0.3182, -0.0354)


EXPECTED_WRONG = {
    ("param", "Table 2", "d2"): 1,
    ("param", "Table 2", "d3"): 1,
    ("param", "2.6.1", "sweep d2 + d3"): 1,
    ("param", "2.6.1", "tower height"): 9,
    ("param", "2.5", "tower centre x"): 9,
    ("param", "2.5", "tower centre y"): 9,
    ("fk", "config1 hand", "p_z"): 4,
    ("ik", "home", "q1"): 5,
    ("ik", "home (printed p)", "q1"): 5,
    ("ik", "config1", "q1"): 5,
    ("ik", "config1 (printed p)", "q1"): 5,
    ("ik", "config1 (printed p)", "q2"): 5,
    ("ik", "config1 (printed p)", "q3"): 5,
    ("ik", "config1 (printed p)", "q4"): 5,
    ("vertex", "v1 down", "q3"): 6,
    ("vertex", "v1 up", "q3"): 6,
    ("vertex", "v3 down", "q4"): 6,
    ("vertex", "v4 down", "q4"): 6,
    ("vertex", "v7 up", "q3"): 6,
    ("vertex", "v5 up", "fails on q2 < 0"): 7,
    ("vertex", "v6 up", "fails on q2 < 0"): 7,
    ("vertex", "v7 up", "fails on q2 < 0"): 7,
    ("vertex", "v8 up", "fails on q2 < 0"): 7,
}
EXPECTED_NOTES = {
    ("fk", "config2", "T[3,4]"): 10,
    ("fk", "config2 hand", "p_z"): 10,
    ("ik", "config2", "p_z"): 10,
    ("ik", "home", "within limits"): 5,
    ("ik", "config1", "within limits"): 5,
}


def test_wrong_values_flagged_exactly_where_the_errata_say():
    rows = report_rows()
    wrong = {(r.section, r.case, r.quantity): r.erratum for r in rows if r.status == "erratum"}
    assert wrong == EXPECTED_WRONG
    assert not [r for r in rows if r.status in ("unexplained", "not reproduced")]


def test_notes_flagged_exactly_where_the_errata_say():
    notes = {(r.section, r.case, r.quantity): r.erratum for r in report_rows() if r.status == "note"}
    assert notes == EXPECTED_NOTES


def test_markers_of_single_rows():
    rows = _rows_by_key()
    assert rows[("vertex", "v1 down", "q3")].marker() == "✗ erratum 6"
    assert rows[("vertex", "v7 up", "q3")].marker() == "✗ erratum 6"
    for joint in ("q1", "q2", "q3", "q4", "q5"):
        for elbow in ("down", "up"):
            assert rows[("vertex", f"v2 {elbow}", joint)].marker() == "✓"
    assert rows[("vertex", "v2 up", "fails on q2 < 0")].marker() == "✓"
    assert rows[("vertex", "v5 up", "fails on q2 < 0")].marker() == "✗ erratum 7"
    assert rows[("fk", "config2", "T[3,4]")].marker() == "⚠ erratum 10"
    assert rows[("fk", "config1 hand", "p_z")].marker(ascii_only=True) == "x erratum 4"


def test_printed_rounding_tolerance():
    rows = _rows_by_key()
    # 0.3897 vs 0.389711 and -0.0354 vs -0.035355 agree within 4-decimal rounding...
    assert rows[("ik", "config1", "p_y")].match
    assert rows[("ik", "config2", "p_z")].match
    # ...but 113.5772 vs 113.5782 (1e-3 deg) does not.
    assert not rows[("vertex", "v1 down", "q3")].match
    assert rows[("vertex", "v1 down", "q3")].tolerance == pytest.approx(math.radians(6e-4))


def test_unexplained_discrepancy_is_reported(monkeypatch):
    known = dict(report.KNOWN_DISCREPANCIES)
    del known[("vertex", "v3 down", "q4")]
    monkeypatch.setattr(report, "KNOWN_DISCREPANCIES", known)
    rows = _rows_by_key()
    assert rows[("vertex", "v3 down", "q4")].status == "unexplained"
    assert report.main([]) == 1


def test_text_has_no_negative_zero():
    text = report.format_report()
    assert "-0.0000" not in text
    assert "0 unexplained" in text


# --- CLI and figures -------------------------------------------------------------------------


def test_cli_prints_the_tables_and_writes_pngs(tmp_path):
    out_dir = tmp_path / "figs"
    env = dict(os.environ, PYTHONIOENCODING="utf-8", MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, "-m", "jenga_gym.report", "--plots", str(out_dir)],
        capture_output=True, text=True, encoding="utf-8", env=env, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "Section 3.3" in out and "IK at the tower vertices" in out
    # The v1 rows carry the printed -113.5772 beside the computed -113.5782 and erratum 6.
    v1_down = [line for line in out.splitlines() if "-113.5772" in line]
    assert v1_down and "✗ erratum 6" in v1_down[0]
    assert "-113.5782" in out and "-43.9813" in out and "67.3407" in out
    assert "✗ erratum 7" in out and "⚠ erratum 10" in out and "✗ erratum 5" in out
    for name in ("workspace", "arm_vertices", "arm_home", "arm_zero", "arm_config1", "arm_config2"):
        path = out_dir / f"{name}.png"
        assert path.is_file(), f"{name}.png missing"
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        assert 5_000 < len(data) < 200_000, f"{name}.png is {len(data)} bytes"


def test_tower_lies_in_the_top_down_workspace():
    from jenga_gym.plots import _footprint_radii, _topdown_reach, workspace_samples
    from jenga_gym.tower import TowerLayout

    tower = TowerLayout()
    w = workspace_samples(n=31)
    near, far = _footprint_radii(tower)
    assert near == pytest.approx(0.25) and far == pytest.approx(math.hypot(0.075, 0.325))
    for z in (0.0, tower.height):
        lo, hi = _topdown_reach(w, z)
        assert lo < near and far < hi, (z, lo, hi)
    # Nothing top-down within the limits reaches behind the base (y < 0), docs/report_errata.md.
    assert w["topdown_rho"].min() > 0


def test_plot_functions_return_figures():
    from matplotlib.figure import Figure

    from jenga_gym.plots import plot_arm_3d, plot_vertex_arms, plot_workspace

    assert isinstance(plot_workspace(n=15), Figure)
    ax = plot_arm_3d(np.radians([0, 66.4218, -113.5782, -42.8436, 0]))
    assert ax.name == "3d" and isinstance(ax.figure, Figure)
    fig = plot_vertex_arms()
    assert len([a for a in fig.axes if a.name == "3d"]) == 8
