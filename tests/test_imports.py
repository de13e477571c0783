"""The package's imports run one way (issue 21): no circle among the modules of src/sloshride.

Every ``import`` and ``from ... import`` of every module is read with :mod:`ast`, at module level and inside
functions alike (a function-level import hides a circle from Python, not from a reader), relative imports
resolved against the importing module's package. ``from pkg import name`` is an edge to ``pkg.name`` when that
is a module, else to ``pkg``. An edge to a submodule also runs through its parent package's ``__init__``, as
Python imports it first.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "sloshride"


def module_names(src: Path = SRC, package: str = PACKAGE) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` under ``src/<package>`` (a package is its ``__init__``)."""
    out = {}
    for path in sorted((src / package).rglob("*.py")):
        parts = path.relative_to(src).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def imports_of(name: str, path: Path, modules: set[str]) -> set[str]:
    """Modules of `modules` that module `name` (file `path`) imports anywhere in its body."""
    is_package = path.name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base for alias in node.names]
        else:
            continue
        for target in targets:
            while target and target not in modules:  # `import a.b.c` of a name inside a module: the module
                target = target.rpartition(".")[0]
            found.update(_with_parents(target, modules) if target else ())
    return found - _with_parents(name, modules)  # its own packages are initialised before it runs


def _with_parents(target: str, modules: set[str]) -> set[str]:
    """`target` and the packages above it (importing ``a.b.c`` runs ``a`` and ``a.b`` first)."""
    parts = target.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts) + 1)} & modules


def import_graph(src: Path = SRC, package: str = PACKAGE) -> dict[str, set[str]]:
    mods = module_names(src, package)
    return {name: imports_of(name, path, set(mods)) for name, path in mods.items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import circle ``[a, b, ..., a]`` of `graph`, or None (depth-first search, three colours).

    A package importing its own submodule (``from . import x`` in ``__init__``) is an ordinary edge; a
    module's edges to its own packages are left out of the graph (:func:`imports_of`: Python runs their
    ``__init__`` before the module), so ``from . import sibling`` is an edge to the sibling alone.
    """
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return [*stack[stack.index(nxt):], nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def _write(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        path = root / "pkg" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_no_import_circle_in_sloshride():
    graph = import_graph()
    assert len(graph) > 40 and graph["sloshride.cli"]  # the parse saw the package
    cycle = find_cycle(graph)
    assert cycle is None, "import circle: " + " -> ".join(cycle)


def test_layers_config_low_config_checks_high_coupling_below_the_stages():
    graph = import_graph()
    assert graph["sloshride.config"] == set()  # schema and defaults: what every layer reads
    importers = sorted(name for name, targets in graph.items() if "sloshride.config_checks" in targets)
    assert importers == ["sloshride.cli"]  # and the workflow (common.smk); never the physics
    coupling = {name: targets for name, targets in graph.items() if name.startswith("sloshride.coupling")}
    assert len(coupling) == 6
    for name, targets in coupling.items():
        assert not {t for t in targets if t.startswith("sloshride.stages")}, name


@pytest.mark.parametrize(("files", "expected"), [
    # a function-level relative import closes a circle
    ({"__init__.py": "", "low.py": "def f():\n    from .high import g\n", "high.py": "from . import low\n"},
     ["pkg.high", "pkg.low", "pkg.high"]),
    # `from ..a import x` from a subpackage; `import pkg.sub.b` absolute
    ({"__init__.py": "", "a.py": "import pkg.sub.b\n", "sub/__init__.py": "", "sub/b.py": "from ..a import x\n"},
     ["pkg.a", "pkg.sub.b", "pkg.a"]),
    # through a package's __init__: importing pkg.sub.b runs pkg.sub first
    ({"__init__.py": "", "a.py": "from .sub.b import y\n", "sub/__init__.py": "from .. import a\n",
      "sub/b.py": ""}, ["pkg.a", "pkg.sub", "pkg.a"]),
    # one way: no circle
    ({"__init__.py": "", "low.py": "import json\n", "high.py": "from .low import f\nfrom . import low\n"}, None),
])
def test_cycle_finder_sees_function_level_relative_and_package_imports(tmp_path, files, expected):
    graph = import_graph(_write(tmp_path, files), "pkg")
    assert find_cycle(graph) == expected
