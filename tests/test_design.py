"""jenga-design: the verdicts of arms that do and do not build, the static load, the sweep, bad input."""

import json
import math

import numpy as np
import pytest

from agents.design import Design, assess, main, parse_spec, parse_sweep, sweep
from jenga_gym.feasibility import load_table, reach_table
from jenga_gym.kinematics import ArmSpec, forward_kinematics
from jenga_gym.sim.statics import static_torques
from jenga_gym.tower import TowerLayout


def test_the_default_arm_reaches_every_pose_with_the_margin_the_report_implies():
    reach = reach_table(ArmSpec())
    assert len(reach) == 54 + 5 + 1 and all(r.reachable for r in reach)
    slots = [r for r in reach if r.name.startswith("slot")]
    assert min(math.degrees(r.margin) for r in slots) >= 24.0  # every placement keeps 24 deg on q1..q4
    assert all(r.elbow == "down" for r in slots)  # the only branch within the limits
    for r in slots:  # the solution is the pose's: the tool tip where the slot is
        np.testing.assert_allclose(forward_kinematics(np.array(r.q))[:3, 3], r.position, atol=1e-9)
    loads = load_table(ArmSpec(), reach)
    assert len(loads) == 54 and max(max(load.ratios) for load in loads) < 0.1  # the servos are far from their limits


def test_the_report_table_2_lengths_do_not_reach_the_top_of_the_tower():
    result = assess(Design(arm=parse_spec(["d2:0.15", "d3:0.20"], ArmSpec())), builds=1, progress=False)
    assert not result["builds_tower"] and result["builds"] == []  # no build is tried with poses out of reach
    unreachable = {r["name"] for r in result["reach"] if not r["reachable"]}
    assert {"slot 51", "slot 52", "slot 53"} <= unreachable and "slot 0" not in unreachable
    assert result["verdict"].startswith("does not build") and "out of reach" in result["verdict"]


def test_a_q3_limit_that_blocks_the_lowest_layer_is_the_verdict():
    result = assess(Design(arm=parse_spec(["q3:-100,-15"], ArmSpec())), builds=0, progress=False)
    assert not result["builds_tower"]
    unreachable = [r for r in result["reach"] if not r["reachable"]]
    assert unreachable[0]["name"] == "slot 0" and "q3" in unreachable[0]["problem"]
    layers = {int(r["name"].split()[1]) // 3 for r in unreachable}
    assert 0 in layers and max(layers) < 9  # the low layers, near the base, where the elbow must bend most


def test_a_block_in_the_cup_loads_joint_2_by_its_weight_times_its_reach():
    spec, mass = ArmSpec(), 0.5
    q = np.array([[0.3, 0.9, -1.6, -0.9, 0.0], [-0.2, 0.5, -1.2, -0.87, 0.4]])
    extra = static_torques(spec, q, mass, 0.01) - static_torques(spec, q)
    for row, angles in zip(extra, q, strict=True):
        tip = forward_kinematics(angles)[:3, 3]
        assert abs(row[1]) == pytest.approx(mass * 9.81 * math.hypot(tip[0], tip[1]), rel=1e-6)
        assert abs(row[0]) < 1e-9  # joint 1 turns about the vertical: the weight has no moment about it


def test_a_sweep_marks_the_cells_that_reach_and_recommends_the_shortest_with_margin(tmp_path):
    result = sweep(Design(), [parse_sweep("d2=0.15:0.20:2"), parse_sweep("d3=0.20:0.25:2")], builds=0, progress=False)
    cells = {(c["d2"], c["d3"]): c for c in result["cells"]}
    assert not cells[(0.15, 0.20)]["all_reachable"] and cells[(0.20, 0.25)]["all_reachable"]
    best = result["recommended"]
    assert best is not None and best["all_reachable"] and best["min_margin_deg"] >= 5.0
    assert all(c["d2"] + c["d3"] >= best["d2"] + best["d3"] for c in result["cells"]
               if c["all_reachable"] and c["min_margin_deg"] >= 5.0)


def test_the_command_builds_the_tower_with_the_default_arm(tmp_path, capsys):
    # One whole 54-block build by the expert (~15 s): the verdict must come from a real build.
    assert main(["--builds", "1", "--output", str(tmp_path), "--no-progress"]) == 0
    result = json.loads((tmp_path / "assessment.json").read_text())
    assert result["builds_tower"] and result["builds"][0]["blocks_placed"] == 54
    assert result["verdict"].startswith("builds: 1/1 towers")
    assert (tmp_path / "reach.png").stat().st_size > 10_000
    assert "| slot 53 | yes |" in (tmp_path / "assessment.md").read_text()
    # The expert's build is a real one, so it cannot beat the pace limit (it takes about 2.7 times as long).
    limit = result["pace_limit"]["cartesian"]["seconds_per_block"]
    assert limit < result["builds"][0]["sim_seconds_per_block"] < 4 * limit
    out = capsys.readouterr().out
    assert "builds: 1/1" in out and "No build can be faster than 41.7 control steps per block in cartesian" in out


def test_a_tower_out_of_reach_is_a_verdict_not_a_traceback(tmp_path, capsys):
    assert main(["--tower", "0.6,0.6", "--builds", "0", "--output", str(tmp_path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "does not build: 54 pose(s) unreachable" in out and "No build can be faster" not in out


@pytest.mark.parametrize("argv, message", [
    (["--spec", "d7:0.2"], "--spec has no parameter 'd7'"),
    (["--spec", "q3:-15,-150"], "reversed or empty"),
    (["--spec", "d2:-0.1"], "d2 must be a finite length > 0"),
    (["--sweep", "d2=0.3:0.15:4", "d3=0.2:0.3:3"], "0 < START < STOP"),
    (["--sweep", "q3=0.1:0.2:3", "d3=0.2:0.3:3"], "NAME one of d1, d2, d3, d4, d5, tower_distance"),
    (["--sweep", "d2=0.1:0.2:3", "d2=0.2:0.3:3"], "two different parameters"),
    (["--tower", "0.1"], "--tower takes X,Y"),
])
def test_bad_input_is_refused_with_the_value_and_the_range(argv, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        main([*argv, "--output", str(tmp_path)])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err


def test_the_tower_distance_moves_the_tower_along_its_bearing():
    design = Design().with_value("tower_distance", 0.4)
    x, y = design.layout.center
    assert math.hypot(x, y) == pytest.approx(0.4)
    assert math.atan2(y, x) == pytest.approx(math.atan2(TowerLayout().center[1], TowerLayout().center[0]))


def test_an_arm_that_reaches_the_top_slots_without_room_to_carry_over_them_is_warned():
    # d2 + d3 = 0.425 m reaches every slot, but not the carry height over the top layers: the expert's
    # builds stop at block 50 on this arm (results/design).
    result = assess(Design(arm=parse_spec(["d2:0.225", "d3:0.2"], ArmSpec())), builds=0, progress=False)
    assert result["builds_tower"]  # every pose reachable and held: no build ran to say otherwise
    assert "less room to rise than the expert's carry needs (45 mm): slot 50" in result["verdict"]
    assert "less room to rise" not in assess(Design(), builds=0, progress=False)["verdict"]
