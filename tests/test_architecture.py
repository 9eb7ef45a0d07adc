"""The layering of docs/architecture.md, checked on the source: no import circle among the
park_env and agents modules, every import points to the same or a lower layer, and the pure
layers import no gymnasium, pygame, matplotlib or torch (statically, and at run time for
``park_env.core``)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("park_env", "agents")

# Layer of each module, lowest first: the longest matching prefix decides. A module may import
# modules of its own layer and of lower ones (docs/architecture.md#layers).
LAYERS: dict[str, int] = {
    "park_env": 0,  # the package root: the env-id table and registration, by name only
    "park_env.registration": 0,
    "park_env.core": 0,
    "park_env.sim": 1,
    "park_env.task": 2,
    "park_env.plan_bank": 2,
    "park_env.analysis": 2,  # analyses of the planner over scenes: core only
    "park_env.viz": 3,
    "park_env.envs": 4,
    "agents": 5,
    "park_env.cli": 5,
}
LAYER_NAMES = ("core", "sim", "task", "viz", "envs", "applications")

HEAVY = {"gymnasium", "pygame", "matplotlib", "PIL", "torch", "stable_baselines3", "sb3_contrib"}
HEAVY |= {"highway_env", "ray", "minari"}
# Third-party packages a layer may import beyond numpy, numba and the standard library.
ALLOWED_HEAVY: dict[int, set[str]] = {
    0: set(),
    1: {"highway_env"},  # park_env.sim.hw_vehicle wraps highway-env's vehicle
    2: set(),
    3: {"pygame", "matplotlib", "PIL"},
    4: HEAVY,
    5: HEAVY,
}
# The registry imports gymnasium only inside register_envs, which runs once gymnasium is loaded.
ALLOWED_HEAVY_IN = {"park_env.registration": {"gymnasium"}}


def module_files() -> dict[str, Path]:
    found = {}
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            found[".".join(parts)] = path
    return found


MODULES = module_files()


def imported_names(name: str, path: Path) -> set[str]:
    """Every module name an ``import`` statement in the file names, at any depth (imports inside
    functions count: a lazy import still ties the two modules together)."""
    is_package = path.name == "__init__.py"
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".")[: None if is_package else -1]
                base = base[: len(base) - node.level + 1]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module or ""
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


def internal_imports(name: str) -> set[str]:
    """The park_env / agents modules that module ``name`` imports."""
    out = set()
    for imported in imported_names(name, MODULES[name]):
        while imported and imported not in MODULES:
            imported = imported.rpartition(".")[0]
        if imported and imported != name:
            out.add(imported)
    return out


def layer(name: str) -> int:
    prefixes = [p for p in LAYERS if name == p or name.startswith(p + ".")]
    assert prefixes, f"{name} is in no layer: add it to LAYERS and docs/architecture.md"
    return LAYERS[max(prefixes, key=len)]


GRAPH = {name: internal_imports(name) for name in MODULES}


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def test_the_cycle_finder_finds_a_cycle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert import_cycles(graph) == [["a", "b", "c"]]
    assert import_cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles() -> None:
    assert import_cycles(GRAPH) == []


def test_imports_point_downwards() -> None:
    upward = [
        f"{name} ({LAYER_NAMES[layer(name)]}) imports {dep} ({LAYER_NAMES[layer(dep)]})"
        for name, deps in sorted(GRAPH.items())
        for dep in sorted(deps)
        if layer(dep) > layer(name)
    ]
    assert upward == []


def test_the_package_root_imports_only_the_registry() -> None:
    assert internal_imports("park_env") == {"park_env.registration"}
    assert internal_imports("park_env.registration") == set()


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_heavy_import_in_the_pure_layers(name: str) -> None:
    top_level = {n.split(".")[0] for n in imported_names(name, MODULES[name])}
    allowed = ALLOWED_HEAVY[layer(name)] | ALLOWED_HEAVY_IN.get(name, set())
    assert (top_level & HEAVY) - allowed == set()


def imports_after(code: str) -> set[str]:
    """The heavy packages in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    heavy = sorted(HEAVY)
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {heavy!r} if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return set(out.stdout.split())


def test_importing_the_planner_loads_no_gymnasium() -> None:
    assert imports_after("import park_env.core.planner, park_env.core.plan_file") == set()


def test_importing_the_task_layer_loads_no_gymnasium() -> None:
    loaded = imports_after(
        "import park_env.task.suites, park_env.task.metrics, park_env.plan_bank, "
        "park_env.analysis.planner_sweep_report"
    )
    assert loaded == set()


@pytest.mark.parametrize(
    "code",
    [
        "import park_env\nimport gymnasium as gym",
        "import gymnasium as gym\nimport park_env",
        "import park_env.core.planner\nimport gymnasium as gym\nimport park_env.envs.config",
    ],
    ids=["park_env-first", "gymnasium-first", "core-first"],
)
def test_the_env_ids_are_registered_in_either_import_order(code: str) -> None:
    probe = f"{code}\nfrom park_env import ENV_IDS\nprint(sorted(set(ENV_IDS) - set(gym.registry)))"
    out = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]"
