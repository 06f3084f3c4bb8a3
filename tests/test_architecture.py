"""The package's import graph is layered: parsed from the source (module-level and function-level imports
alike, relative imports resolved), it has no circle, and the creep laws (`jaxcorr/creep/*`) import nothing
of the solve or of what is built on it. A package's `__init__` importing its own submodules (a re-export)
is not an edge; any other import of a package is an edge to its `__init__`."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "jaxcorr"
ABOVE_THE_CREEP_LAWS = ("coupling", "bogie", "_worst", "growth", "wear", "geometric_filter")


def module_files(root=PACKAGE):
    """{dotted module name: path} of every module of the package (a package by its `__init__.py`)."""
    found = {}
    for path in sorted(root.rglob("*.py")):
        parts = (root.name,) + path.relative_to(root).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        found[".".join(parts)] = path
    return found


def imported_modules(path, module, is_package, modules):
    """The package's modules that `module` (at `path`) imports, from every `import` and `from` statement of
    its syntax tree (inside functions too). `from X import y` imports X.y where y is a submodule, otherwise
    X (the module that defines or re-exports y)."""
    package = module.split(".") if is_package else module.split(".")[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                assert node.level <= len(package), f"{module}: relative import beyond the top package"
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            for alias in node.names:
                found.add(f"{target}.{alias.name}" if f"{target}.{alias.name}" in modules else target)
    return found & set(modules)


def import_graph(root=PACKAGE):
    """{module: set of the package's modules it imports}, without a module's imports of itself, of its
    ancestor packages' `__init__` and, for a package, of its own submodules (re-exports)."""
    files = module_files(root)
    graph = {}
    for module, path in files.items():
        is_package = path.name == "__init__.py"
        edges = imported_modules(path, module, is_package, files) - {module}
        edges = {e for e in edges if not module.startswith(e + ".")}
        if is_package:
            edges = {e for e in edges if not e.startswith(module + ".")}
        graph[module] = edges
    return graph


def circles(graph):
    """The strongly connected components of more than one module (Tarjan, iterative), each sorted."""
    index, low, on_stack, stack, found = {}, {}, set(), [], []
    counter = 0
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            v, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[v] = min(low[v], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    component.append(w)
                    if w == v:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


@pytest.fixture(scope="module")
def graph():
    return import_graph()


def test_the_graph_is_read(graph):
    """The parser finds the edges it must: module level, function level (down) and relative to a package."""
    assert len(graph) > 50
    assert {"jaxcorr.contact", "jaxcorr.receptances"} <= graph["jaxcorr.coupling"]
    assert {"jaxcorr.creep.law", "jaxcorr.creep.transient_law"} <= graph["jaxcorr.coupling"]  # in functions
    assert "jaxcorr.creep.fastsim" in graph["jaxcorr.creep.law"]  # from .fastsim import ...
    assert "jaxcorr.contact" in graph["jaxcorr.creep.law"]  # from .. import contact
    assert "jaxcorr.coupling" in graph["jaxcorr.bogie"]


def test_circles_are_found():
    """The component search on small graphs: a circle through a function-level edge counts."""
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"a": {"b"}, "b": set(), "c": {"c"}}) == []
    assert circles({"a": {"b"}, "b": {"a"}, "c": {"d"}, "d": {"c"}}) == [["a", "b"], ["c", "d"]]


def test_a_lazy_import_up_is_an_edge(tmp_path):
    """A package whose leaf imports its user inside a function has a circle."""
    pkg = tmp_path / "jaxcorr"
    (pkg / "creep").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "creep" / "__init__.py").write_text("")
    (pkg / "creep" / "law.py").write_text("def f():\n    from .. import coupling\n")
    (pkg / "coupling.py").write_text("from .creep import law\n")
    g = import_graph(pkg)
    assert g["jaxcorr.creep.law"] == {"jaxcorr.coupling"}
    assert circles(g) == [["jaxcorr.coupling", "jaxcorr.creep.law"]]


def test_no_import_circle(graph):
    assert circles(graph) == []


def test_the_creep_laws_import_nothing_above_them(graph):
    above = {f"jaxcorr.{name}" for name in ABOVE_THE_CREEP_LAWS}
    found = {
        module: sorted(graph[module] & above)
        for module in graph
        if module.startswith("jaxcorr.creep.") and graph[module] & above
    }
    assert found == {}
