"""The benchmark scripts keep up with the package they measure."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", BENCH / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_method_the_step_profile_wraps_exists():
    # profile_step skips a missing method with a one-line notice, so a renamed method would
    # quietly move its time into its caller's row: catch the rename here instead.
    profile = _load("profile_step")
    missing = [f"{owner.__name__}.{name}" for owner, name, _ in profile.TARGETS if name not in owner.__dict__]
    assert not missing, f"bench/profile_step.py wraps methods the package no longer has: {missing}"


def _aims():
    if str(BENCH) not in sys.path:
        sys.path.insert(0, str(BENCH))  # the scripts import their shared helpers as `common`
    return _load("aims")


def _result(script: str, aims: list[dict]) -> dict:
    return {"script": script, "command": f"python bench/{script}.py --x 1", "date": "2026-12-24",
            "machine": "a machine", "figures": {}, "aims": aims}


def test_the_aims_table_is_made_of_each_scripts_aims_and_fills_only_its_place_on_a_page(tmp_path):
    aims = _aims()
    random = {"workload": "random", "measured": "1.35x / 1.40x panda", "aim": ">= 1.2x", "met": True}
    expert = {"workload": "expert", "measured": "0.94x / 0.91x panda", "aim": ">= 1.2x", "met": False}
    training = {"workload": "training", "measured": "-", "aim": ">= 1.0x", "met": None}
    text = aims.table([_result("env_speed", [random, expert]), _result("train_speed", [training])])
    rows = text.splitlines()
    assert rows[2] == "| random | `python bench/env_speed.py --x 1` | 1.35× / 1.40× panda | ≥ 1.2× | met |"
    assert rows[3].endswith("| 0.94× / 0.91× panda | ≥ 1.2× | not met |")
    assert rows[4].endswith("| - | ≥ 1.0× | - (no baseline) |")
    page = tmp_path / "speed.md"
    page.write_text(f"# Benchmarks\nbefore\n{aims.BEGIN}\nthe old table\n{aims.END}\nafter\n")
    aims.write_into(page, text)
    written = page.read_text()
    assert "the old table" not in written and text in written
    assert written.startswith("# Benchmarks\nbefore\n") and written.endswith(f"{aims.END}\nafter\n")
    page.write_text("# a page without the markers\n")
    with pytest.raises(SystemExit, match="marker"):
        aims.write_into(page, text)


def test_the_benchmarks_write_their_figures_and_aims_in_one_quick_run(tmp_path):
    # Tiny sizes of three of the four scripts (about 15-35 s, mostly one whole build by the expert); the
    # fourth, policy_build, builds the tower three times with the shipped clone, too long for the suite.
    done = subprocess.run([sys.executable, str(BENCH / "aims.py"), "--quick", "--skip-panda", "--out", str(tmp_path),
                           "--only", "env_speed,train_speed,whole_build"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    results = {name: json.loads((tmp_path / f"{name}.json").read_text())
               for name in ("env_speed", "train_speed", "whole_build")}
    assert all(row["met"] is None for result in results.values() for row in result["aims"])  # no baseline
    assert [len(result["aims"]) for result in results.values()] == [2, 1, 1]
    configurations = results["env_speed"]["figures"]["configurations"]
    assert sorted(configurations) == ["Jenga cartesian expert", "Jenga cartesian random", "Jenga joint expert",
                                      "Jenga joint random"]
    assert all(c["rate"] > 0 and c["x_panda"] is None for c in configurations.values())
    assert set(results["train_speed"]["figures"]["JengaTower-v0 (cartesian)"]["ms_per_step"]) == {
        "env.step", "gradient steps", "the rest"}
    fast = results["whole_build"]["figures"]["fast"]
    assert (fast["placed_min"], fast["built"], fast["builds"]) == (54, 1, 1)
    assert results["whole_build"]["command"].startswith("python bench/whole_build.py --builds 1")
    assert "| env step, random actions, resets included (cartesian / joint) |" in done.stdout
    refused = subprocess.run([sys.executable, str(BENCH / "aims.py"), "--quick", "--write", str(BENCH / "aims.py")],
                             capture_output=True, text=True, timeout=60)
    assert refused.returncode == 2 and "--quick" in refused.stderr
