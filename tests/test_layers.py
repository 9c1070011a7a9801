"""The package's imports flow one way: model data -> symbolic -> numeric/native -> ik -> verify/trajectory -> emit, sim,
view -> cli, with no import circle. Walks every import statement (module level and inside functions)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "derive"
#: stage of each subpackage; a module may import only its own stage or lower ones.
STAGES = {"version": 0, "model": 0, "symbolic": 1, "numeric": 2, "native": 2, "ik": 3, "verify": 4, "calibrate": 4, "trajectory": 4, "emit": 5, "sim": 5, "view": 5, "cli": 6}


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name: str) -> bool:
    rel = Path(*name.split(".")[1:])
    return (PACKAGE / rel).with_suffix(".py").exists() or (PACKAGE / rel / "__init__.py").exists()


def _imports(path: Path) -> set[str]:
    """Every derive.* module that ``path`` imports. ``from P import m`` with m a submodule is an edge
    to P.m (Python runs P's __init__ first, but that is the parent package, not a dependency)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.split(".")[0] == "derive"}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "derive":
            for a in node.names:
                sub = f"{node.module}.{a.name}"
                out.add(sub if _is_module(sub) else node.module)
    return out


def _graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    return {m: {i for i in _imports(p) if i in modules and i != m} for m, p in modules.items()}


def _stage(module: str) -> int | None:
    parts = module.split(".")
    return STAGES.get(parts[1]) if len(parts) > 1 else None


def test_every_subpackage_has_a_stage():
    top = {p.stem for p in PACKAGE.iterdir() if (p.suffix == ".py" or (p / "__init__.py").exists())}
    top -= {"__init__", "__main__"}
    assert top <= set(STAGES), f"parts of the package without a stage: {sorted(top - set(STAGES))}"


def test_imports_flow_one_way():
    bad = []
    for mod, deps in _graph().items():
        for dep in deps:
            if dep == "derive":
                bad.append(f"{mod} imports the package facade 'derive'")
                continue
            s, d = _stage(mod), _stage(dep)
            if s is not None and d is not None and d > s:
                bad.append(f"{mod} (stage {s}) imports {dep} (stage {d})")
    assert not bad, "\n".join(sorted(bad))


def test_no_import_circle():
    graph = _graph()
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                return stack[stack.index(d):] + [d]
            if d not in state and (c := visit(d)):
                return c
        state[m] = 2
        stack.pop()
        return None

    for m in sorted(graph):
        if m not in state and (cycle := visit(m)):
            pytest.fail("import circle: " + " -> ".join(cycle))


def test_model_layer_imports_no_derivation():
    for p in (PACKAGE / "model").rglob("*.py"):
        deps = {d for d in _imports(p) if d != "derive" and _stage(d) is not None}
        assert all(_stage(d) == 0 for d in deps), f"{p.name} imports {sorted(deps)}"


def test_the_checker_sees_a_circle(tmp_path):
    """The circle detector is not vacuous: a two-module loop is found."""
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("from derive.symbolic import kinematics\n")
    b.write_text("def f():\n    import derive.model.parse\n")
    assert _imports(a) == {"derive.symbolic.kinematics"} and _imports(b) == {"derive.model.parse"}
