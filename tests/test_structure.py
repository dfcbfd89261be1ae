"""The project's shape: imports flow one way with no cycle, every command is installed and
answers ``--help`` and bad flags the way argparse does, and no file points outside the repository."""

from __future__ import annotations

import ast
import importlib
import inspect
import re
import subprocess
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


def _imports_pybullet(path: Path) -> bool:
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import) and any(a.name.split(".")[0] == "pybullet" for a in node.names):
            return True
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "pybullet":
            return True
    return False


def test_the_simulation_owns_every_pybullet_call():
    modules = _project_modules()
    users = sorted(name for name, path in modules.items() if _imports_pybullet(path))
    assert users and all(name.startswith("jenga_gym.sim.") for name in users), users


# The env's parts: what composes the episode, and the pieces it composes.
ENV_PARTS = ("jenga_gym.envs.controllers", "jenga_gym.envs.placement", "jenga_gym.envs.observation")
_SCENE_INTERNALS = {"arm", "suction", "blocks", "world"}


def test_controllers_tasks_and_observations_import_no_agent_and_no_env():
    graph = import_graph()
    for module in ENV_PARTS:
        assert module in graph, module
        assert not any(e.startswith("agents") or e == "jenga_gym.envs.jenga_tower" for e in graph[module]), \
            (module, graph[module])


def test_the_env_uses_the_scene_through_its_own_methods():
    """No private name of the simulation is imported into jenga_gym.envs, and nothing there reaches
    through the scene to its arm, suction, blocks or world."""
    for path in sorted((ROOT / "jenga_gym" / "envs").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("jenga_gym.sim"):
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, (path.name, private)
            if isinstance(node, ast.Attribute) and node.attr in _SCENE_INTERNALS:
                inner = node.value
                owner = inner.attr if isinstance(inner, ast.Attribute) else getattr(inner, "id", None)
                assert owner != "scene", f"{path.name}:{node.lineno}: scene.{node.attr}"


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


# Notes kept outside the repository (a design file, the seed report, the shared folder beside the
# checkout) are not there for a user of the repository, so the project keeps its own in docs/.
_OUTSIDE = re.compile(r"design\.md|\.\.[/\\]shared|shared[/\\](?:design|seeds)", re.IGNORECASE)
_NOT_PROJECT = {".git", ".venv", "out", "logs", "build", "__pycache__", ".pytest_cache", ".ruff_cache"}


def _repository_files(root: Path) -> list[Path]:
    """The git-tracked files under ``root``; outside a git checkout, every file but the venv and outputs."""
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True).stdout
        return [root / name for name in listed.decode().split("\0") if name]
    except (OSError, subprocess.CalledProcessError):
        return [path for path in root.rglob("*") if path.is_file()
                and not any(part in _NOT_PROJECT or part.endswith(".egg-info")
                            for part in path.relative_to(root).parts)]


def outside_references(root: Path) -> list[str]:
    """``path:line: text`` of every line of a text file in the repository that points outside it."""
    found = []
    for path in _repository_files(root):
        try:
            text = path.read_bytes().decode("utf-8")
        except (OSError, UnicodeDecodeError):  # binary (figures, models, arrays) or gone
            continue
        if "\0" in text:
            continue
        found += [f"{path.relative_to(root)}:{n}: {line.strip()}"
                  for n, line in enumerate(text.splitlines(), 1) if _OUTSIDE.search(line)]
    return found


def test_outside_reference_finder_sees_one(tmp_path):
    # The references are spelled in pieces so that this file does not match itself.
    design, shared, seed = ("design" + ".md").upper(), ".." + "/shared", "/".join(("shared", "seeds", "000.txt"))
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    (tmp_path / "notes.md").write_text(f"See docs/physics.md.\nThe errata: {shared}/{design}\n")
    (tmp_path / "code.py").write_text(f"# seed: {seed}\n")
    (tmp_path / "figure.png").write_bytes(b"\x89PNG\0 " + design.encode())
    (tmp_path / "untracked.md").write_text(design)
    subprocess.run(["git", "add", "notes.md", "code.py", "figure.png"], cwd=tmp_path, check=True)
    assert sorted(outside_references(tmp_path)) == [f"code.py:1: # seed: {seed}",
                                                   f"notes.md:2: The errata: {shared}/{design}"]


def test_no_file_points_outside_the_repository():
    assert (ROOT / "docs" / "report_errata.md").is_file(), "the project's own notes are in docs/"
    found = outside_references(ROOT)
    assert not found, "files pointing outside the repository (move what they need into docs/):\n" + "\n".join(found)
