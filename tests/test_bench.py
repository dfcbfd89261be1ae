"""The benchmark scripts keep up with the package they measure."""

import importlib.util
from pathlib import Path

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
