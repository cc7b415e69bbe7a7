"""The package's layout: the pipeline's import graph has no cycles, nothing
imports the command line, every task name comes from the registry, and no
file points outside the repository.

    pytest tests/test_layout.py -s     prints the package-level import graph
"""

import ast
import re
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "screwlfd_drake"


def module_name(path):
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph():
    """module -> the package's modules it imports (at the top or inside functions)."""
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = defaultdict(set)
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            for t in targets:
                if t in modules and t != name:
                    graph[name].add(t)
    return modules, graph


def cycles(graph):
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def test_no_module_imports_one_that_imports_it_back():
    _, graph = import_graph()
    assert cycles(graph) == []


def test_nothing_in_the_package_imports_the_command_line():
    _, graph = import_graph()
    offenders = {m: sorted(t for t in targets if t.startswith("screwlfd_drake.commands")
                           or t == "screwlfd_drake.cli")
                 for m, targets in graph.items()
                 if not (m.startswith("screwlfd_drake.commands")
                         or m in ("screwlfd_drake.cli", "screwlfd_drake.__main__"))}
    assert {m: t for m, t in offenders.items() if t} == {}


def test_at_most_eight_modules_at_the_top_level():
    top = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert len(top) <= 8, top


def test_task_names_are_listed_only_in_the_registry():
    """A tuple or dict literal naming two or more tasks is a second task list."""
    names = ("peg", "lock", "battery", "screw")
    registry = PACKAGE / "tasks" / "__init__.py"
    found = []
    for path in PACKAGE.rglob("*.py"):
        if path == registry:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
                items = node.elts
            elif isinstance(node, ast.Dict):
                items = node.keys
            else:
                continue
            listed = {i.value for i in items if isinstance(i, ast.Constant) and i.value in names}
            if len(listed) >= 2:
                found.append(f"{path.relative_to(REPO)}:{node.lineno}")
    assert found == []


def test_no_file_points_outside_the_repository():
    pattern = re.compile(r"\.\./shared|DESIGN\.md|reference/parameters\.yaml|reference/paper")
    offenders = []
    for path in REPO.rglob("*"):
        if (path.is_file() and ".git" not in path.parts and path.suffix in
                (".py", ".md", ".yaml", ".toml", ".txt", ".cfg", ".sh", "") and path.stat().st_size < 1e6):
            text = path.read_text(errors="ignore")
            if path.resolve() != Path(__file__).resolve() and pattern.search(text):
                offenders.append(str(path.relative_to(REPO)))
    assert offenders == []


def test_print_the_package_graph():
    """Not a check: `pytest -s` shows which pipeline package uses which."""
    _, graph = import_graph()
    packages = defaultdict(set)
    for m, targets in graph.items():
        a = (m.split(".") + ["__init__"])[1]
        for t in targets:
            b = (t.split(".") + ["__init__"])[1]
            if a != b:
                packages[a].add(b)
    for a in sorted(packages):
        print(f"{a:15s} -> {', '.join(sorted(packages[a]))}")
