"""The docs site builds from the checkout with every warning an error, and its pages are there."""

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("sphinx")
pytest.importorskip("myst_parser")
pytest.importorskip("furo")

DOCS = Path(__file__).resolve().parent.parent / "docs"
PAGES = ("index", "getting_started", "environment", "ladder", "expert", "training", "results", "arm", "report_errata",
         "simulation", "physics", "ray", "speed", "benchmarks", "development", "api")


def test_the_site_builds_without_a_warning(tmp_path):
    # -W: a warning (a broken docstring table, a missing page, a bad reference) fails the build, -E: no cache.
    done = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-E", "-q", "-b", "html", str(DOCS), str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    for page in PAGES:
        assert (tmp_path / f"{page}.html").exists(), page
    environment = (tmp_path / "environment.html").read_text()
    # The env reference is generated from the class docstring: its tables are there.
    assert "observation field" in environment and "joint_angles" in environment and "<table" in environment
    assert "JengaLayerJointsDense-v1" in (tmp_path / "ladder.html").read_text()
