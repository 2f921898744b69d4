"""Imports point one way, and folders are layers: simulation and leaderboard data (tt_envs) →
leaderboard (tt_leaderboard: runner and agent API) → agents (tt_agents) → teacher / data / students →
the CLI. Checked on the source (every ``import`` statement, module-level or not), so a cycle cannot
hide inside a function. The deprecated aliases at the old paths (:data:`SHIMS`) are the one exception:
each may import its new home, and nothing else of ours."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("tt_envs", "tt_leaderboard", "tt_agents", "teacher", "tt_data", "students", "tt_cli")

#: The layer of every top-level package; a module's layer is its package's.
LAYERS: dict[str, int] = {
    "tt_envs": 0,
    "tt_leaderboard": 1,
    "tt_agents": 2,
    "teacher": 3,
    "tt_data": 3,
    "students": 3,
    "tt_cli": 4,
}
#: Deprecated aliases at the old paths of moved modules (old module -> its new home). A shim only
#: re-exports its new home's names, so it may import its new home, even upward (tt_envs ->
#: tt_leaderboard), and no other module of ours; and no module of ours may import a shim.
SHIMS: dict[str, str] = {
    "tt_agents.base": "tt_leaderboard.agent",
    "tt_agents.sensor_interface": "tt_leaderboard.sensor_interface",
    "tt_envs.leaderboard.runner": "tt_leaderboard",
}
#: Within the agents layer, these packages must not import each other in this direction.
FORBIDDEN_SAME_LAYER = (("tt_agents", "teacher"), ("tt_agents", "students"), ("tt_data", "students"), ("teacher", "students"))
#: Heavy packages that may be imported inside a function, so that importing a module stays cheap; a
#: project module that imports one of them at its top (directly or through another) may be too.
LAZY_OK = ("torch", "stable_baselines3", "tensorboard", "h5py", "hdf5plugin", "ray", "minari", "scipy")


def _layer(module: str) -> int:
    return LAYERS[module.split(".")[0]]


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for f in (ROOT / pkg).rglob("*.py"):
            parts = f.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = f
    return out


def _imports(path: Path, module: str) -> list[tuple[str, int, bool]]:
    """(imported module, line, inside a function) for every import of ``path``."""
    tree = ast.parse(path.read_text(), str(path))
    found: list[tuple[str, int, bool]] = []

    def visit(node: ast.AST, in_func: bool) -> None:
        for child in ast.iter_child_nodes(node):
            f = in_func or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import):
                found.extend((a.name, child.lineno, f) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
                base = package[: len(package) - child.level + 1] if child.level else []
                found.append((".".join(base + ([child.module] if child.module else [])), child.lineno, f))
            elif not (isinstance(child, ast.If) and _is_type_checking(child)):
                visit(child, f)

    visit(tree, False)
    return found


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def _heavy(mods: dict[str, Path]) -> set[str]:
    """Project modules whose import loads a :data:`LAZY_OK` package (module-level imports, transitively)."""
    top = {m: [n for n, _line, in_func in _imports(p, m) if not in_func] for m, p in mods.items()}
    heavy = {m for m, names in top.items() if any(n.split(".")[0] in LAZY_OK for n in names)}
    grew = True
    while grew:
        grew = False
        for m, names in top.items():
            if m not in heavy and any(n in heavy or any(n.startswith(h + ".") for h in heavy) for n in names):
                heavy.add(m)
                grew = True
    return heavy


def _violations() -> tuple[list[str], list[str]]:
    mods = _modules()
    heavy = _heavy(mods)
    upward, lazy = [], []
    for mod, path in sorted(mods.items()):
        for name, line, in_func in _imports(path, mod):
            top = name.split(".")[0]
            where = f"{path.relative_to(ROOT)}:{line}"
            if top in PACKAGES:
                if mod in SHIMS:
                    if name != SHIMS[mod]:
                        upward.append(f"{where}: {mod} is a shim of {SHIMS[mod]} and imports {name}")
                elif name in SHIMS:
                    upward.append(f"{where}: {mod} imports the deprecated {name} (import {SHIMS[name]})")
                elif _layer(name) > _layer(mod):
                    upward.append(f"{where}: {mod} (layer {_layer(mod)}) imports {name} (layer {_layer(name)})")
                for a, b in FORBIDDEN_SAME_LAYER:
                    if mod.split(".")[0] == a and top == b:
                        upward.append(f"{where}: {a} must not import {b} ({name})")
            if in_func and top not in LAZY_OK and name not in heavy:
                lazy.append(f"{where}: {mod} imports {name} inside a function")
    return upward, lazy


def test_imports_point_one_way():
    upward, _ = _violations()
    assert not upward, "imports against the layer order:\n" + "\n".join(upward)


def test_only_heavy_optional_packages_are_imported_lazily():
    _, lazy = _violations()
    assert not lazy, "in-function imports (move them to the module top):\n" + "\n".join(lazy)


@pytest.mark.parametrize(
    "module, layer", [("tt_envs.world", 0), ("tt_envs.envs.route_env", 0), ("tt_envs.leaderboard.scoring", 0),
                      ("tt_leaderboard.agent", 1), ("tt_leaderboard.runner", 1), ("tt_agents.autopilot", 2),
                      ("teacher.policy", 3), ("students.tcp.model", 3), ("tt_cli.main", 4)]
)
def test_layer_table(module, layer):
    assert _layer(module) == layer


def test_every_package_has_a_layer_and_every_shim_exists():
    assert set(LAYERS) == set(PACKAGES)
    mods = _modules()
    assert all(old in mods and new in mods for old, new in SHIMS.items())


def test_the_checker_sees_a_hidden_upward_import(tmp_path):
    """The checker itself: an upward import inside a function is reported (so the tests above can fail)."""
    f = tmp_path / "m.py"
    f.write_text("def f():\n    from teacher.policy import RoachPolicy\n    import torch\n")
    found = _imports(f, "tt_envs.world")
    assert ("teacher.policy", 2, True) in found and ("torch", 3, True) in found
    assert _layer("teacher.policy") > _layer("tt_envs.world")
