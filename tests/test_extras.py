"""jenga_gym.extras: a feature whose extra is missing says which extra to install, in one line; and the extras of
pyproject.toml are the ones the module names."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from jenga_gym import extras
from jenga_gym.extras import EXTRAS, MissingExtra, exits_on_missing_extra, require

REPO = Path(__file__).resolve().parent.parent
tomllib = pytest.importorskip("tomllib")  # Python 3.11+


def _hide(monkeypatch, *names: str) -> None:
    real = importlib.util.find_spec
    monkeypatch.setattr(extras.importlib.util, "find_spec", lambda name, *a: None if name in names else real(name, *a))


def test_an_installed_extra_passes():
    for extra in EXTRAS:  # the test environment has every extra
        require(extra, "anything")


def test_a_missing_module_names_its_extra(monkeypatch):
    _hide(monkeypatch, "torch", "minari")
    with pytest.raises(MissingExtra) as exc:
        require("train", "loading an SB3 model")
    message = str(exc.value)
    assert message.startswith("loading an SB3 model needs the 'train' extra (torch, minari not installed)")
    assert 'pip install "jenga_gym[train]"' in message and "\n" not in message
    with pytest.raises(ValueError, match=r"extra must be one of \['ray', 'train', 'video'\], got 'gpu'"):
        require("gpu", "x")


def test_a_command_ends_with_the_one_line(monkeypatch):
    _hide(monkeypatch, "ray")

    @exits_on_missing_extra
    def main(argv=None):
        require("ray", "--ray-address")
        return 0

    with pytest.raises(SystemExit) as exc:
        main([])
    assert str(exc.value).startswith("error: --ray-address needs the 'ray' extra (ray not installed)")


def test_commands_check_their_extras_before_any_work(monkeypatch, tmp_path, capsys):
    from agents import evaluate, training

    _hide(monkeypatch, "stable_baselines3")
    with pytest.raises(SystemExit) as exc:
        training.main(["--algo", "sac", "-f", str(tmp_path)])
    assert "training needs the 'train' extra" in str(exc.value) and not list(tmp_path.iterdir())
    with pytest.raises(SystemExit) as exc:
        evaluate.main(["--policy", str(REPO / "models" / "bc_sac_JengaTower-v0.zip"), "--episodes", "1",
                       "--output", str(tmp_path / "eval")])
    assert "an SB3 model (loading, training or exporting one) needs the 'train' extra" in str(exc.value)


def test_pyproject_extras_bring_the_modules_named():
    optional = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    assert set(EXTRAS) <= set(optional) and optional["all"] == [f"jenga_gym[{','.join(EXTRAS)}]"]
    for extra, modules in EXTRAS.items():
        packages = " ".join(optional[extra]).lower().replace("-", "_")
        for module in modules:
            assert module.split("_")[0] in packages, (extra, module)
    core = " ".join(tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["dependencies"]).lower()
    assert not any(heavy in core for heavy in ("torch", "stable-baselines3", "ray", "minari", "imageio"))
