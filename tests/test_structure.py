"""The project's shape: imports flow one way with no cycle, and every command is installed and
answers ``--help`` and bad flags the way argparse does."""

from __future__ import annotations

import ast
import importlib
import inspect
import sys
from pathlib import Path

import pytest
import tomllib

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("jenga_gym", "agents")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _project_modules() -> dict[str, Path]:
    modules = {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}
    modules["train"] = ROOT / "train.py"
    return modules


def _resolve(name: str, modules: dict[str, Path]) -> str | None:
    """The project module an imported name belongs to (``a.b.c`` may be a module or a name in ``a.b``)."""
    while name:
        if name in modules:
            return name
        name = name.rpartition(".")[0]
    return None


def import_graph() -> dict[str, set[str]]:
    """Module -> the project modules it imports, counting imports inside functions."""
    modules = _project_modules()
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")
                    base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
                targets = [f"{base}.{alias.name}" for alias in node.names] + [base]
            for target in targets:
                resolved = _resolve(target, modules)
                # A package's __init__ importing its own submodules is not a cycle through the package.
                if resolved and resolved != name and not resolved.startswith(name + "."):
                    edges.add(resolved)
        graph[name] = edges
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a list of modules (first == last), or None."""
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        stack.pop()
        state[node] = 2
        return None

    for start in sorted(graph):
        if start not in state and (cycle := visit(start)):
            return cycle
    return None


def test_cycle_finder_sees_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_no_import_cycle():
    graph = import_graph()
    assert "agents.evaluate" in graph and graph["agents.evaluate"], "the graph should see the evaluation's imports"
    assert find_cycle(graph) is None


def test_data_flows_one_way():
    graph = import_graph()
    # The package knows nothing of the agents, the kinematics nothing of the simulation, and
    # the simulation nothing of the task built on it.
    for module, edges in graph.items():
        if module.startswith("jenga_gym"):
            assert not any(e.startswith("agents") or e == "train" for e in edges), (module, edges)
        if module.startswith("jenga_gym.sim"):
            assert not any(e.startswith(("jenga_gym.envs", "jenga_gym.success")) for e in edges), (module, edges)
    kinematics = ast.dump(ast.parse((ROOT / "jenga_gym" / "kinematics.py").read_text()))
    assert "pybullet" not in kinematics


def _console_scripts() -> dict[str, str]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]


def test_every_command_is_a_console_script():
    targets = set(_console_scripts().values())
    for module in ("agents.training", "agents.evaluate", "agents.demos", "agents.scripted", "jenga_gym.report",
                   "agents.policies", "agents.curves", "agents.sweep"):
        assert f"{module}:main" in targets, module


@pytest.mark.parametrize("script", sorted(_console_scripts()))
def test_console_script_help_and_bad_flag(script, capsys):
    module, _, func = _console_scripts()[script].partition(":")
    main = getattr(importlib.import_module(module), func)
    # The generated script runs sys.exit(main()): anything but an int or None would exit 1.
    assert inspect.signature(main).return_annotation in ("int", "None", int, None), script
    with pytest.raises(SystemExit) as exit_help:
        main(["--help"])
    assert exit_help.value.code == 0
    assert "usage:" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_bad:
        main(["--no-such-flag"])
    assert exit_bad.value.code == 2
    assert "error:" in capsys.readouterr().err


def test_console_scripts_are_installed():
    bin_dir = Path(sys.executable).parent
    missing = [s for s in _console_scripts() if not (bin_dir / s).exists()]
    assert not missing, f"not installed next to {sys.executable}: {missing} (reinstall the project)"
