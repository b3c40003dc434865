"""Which library source files a workflow script runs: its static import graph.

Each Snakemake rule declares the ``cohesive`` modules its script imports,
directly or transitively, as input files (``input: code=...``), so that
editing one of them reruns exactly the rules that execute it.  The graph is
read from the source (``ast``), never from a hand-kept list:

- every ``import`` / ``from ... import`` statement counts, at module level,
  inside functions, under ``if`` or ``try`` (a superset of what one run
  imports, never a subset);
- ``from cohesive.a import b`` depends on ``cohesive.a`` and, when ``b`` is a
  submodule, on ``cohesive.a.b``; relative imports are resolved;
- importing ``cohesive.a.b`` runs ``cohesive/__init__.py`` and
  ``cohesive/a/__init__.py`` first, so those (and what they import) count.

A package ``__init__`` that re-exports its submodules therefore makes every
importer of any one submodule depend on all of them: keep them lean.

Lazy re-exports (PEP 562).  A package ``__init__`` may declare names it loads
on first access in a module-level table ``_LAZY = {"name": "cohesive.pkg.sub",
...}`` (a literal dict of strings, read here with ``ast.literal_eval``) and
resolve them in its ``__getattr__`` from that table (``importlib``, no import
statement, so the package itself does not depend on the targets).  A target
counts for a module only through a statement that can reach that name:

- ``from pkg import name``: the target of ``name``;
- ``from pkg import *``: every target;
- a statement that binds the package object itself (``import pkg``,
  ``import pkg as x``, ``from parent import pkg``, and ``import pkg.sub``
  without ``as``, which binds the top-level name through which ``pkg`` is
  reached): every target, since any attribute may be read from it.

A package ``__init__`` that defines a module-level ``__getattr__`` without
such a table is refused (its loads would be invisible here).
"""
from __future__ import annotations

import ast
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

#: the source directory of this checkout (``src/``), holding the ``cohesive`` package
SRC = Path(__file__).resolve().parents[2]
PACKAGE = "cohesive"


@dataclass(frozen=True)
class ImportGraph:
    """The import graph of one package.

    Attributes
    ----------
    src : Path
        Directory that holds the package directory.
    files : Mapping[str, Path]
        Module name (``cohesive.study.tables``; a package by its own name) -> source file.
    imports : Mapping[str, frozenset[str]]
        Module name -> the package's modules it imports directly (parent packages included,
        lazily exported submodules by the rule of the module docstring).
    lazy : Mapping[str, Mapping[str, str]]
        Package name -> its ``_LAZY`` table (name -> submodule), for the packages that have one.
    """

    src: Path
    files: Mapping[str, Path]
    imports: Mapping[str, frozenset[str]]
    lazy: Mapping[str, Mapping[str, str]]

    def closure(self, modules) -> frozenset[str]:
        """``modules`` and everything they import, transitively."""
        seen, todo = set(), list(modules)
        while todo:
            m = todo.pop()
            if m not in seen:
                seen.add(m)
                todo.extend(self.imports.get(m, ()))
        return frozenset(seen)

    def importers(self, module: str) -> frozenset[str]:
        """Modules of the package that import ``module`` directly or transitively (itself excluded)."""
        return frozenset(m for m in self.files if m != module and module in self.closure(self.imports[m]))


def module_name(path: Path, src: Path) -> str:
    """``src/cohesive/a/b.py`` -> ``cohesive.a.b``; ``src/cohesive/a/__init__.py`` -> ``cohesive.a``."""
    parts = list(Path(path).resolve().relative_to(Path(src).resolve()).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _with_parents(name: str) -> list[str]:
    """``a.b.c`` -> ``[a, a.b, a.b.c]`` (importing a module runs its packages' ``__init__`` first)."""
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts) + 1)]


def imported_names(tree: ast.AST, this: str | None = None, is_package: bool = False) -> set[str]:
    """Every dotted name an import statement anywhere in ``tree`` may load.

    ``this`` is the importing module's name (needed for relative imports);
    for ``from x import y`` both ``x`` and ``x.y`` are returned (``x.y`` may
    be a submodule; callers keep only names that are modules).
    """
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            mod = _from_module(node, this, is_package)
            if mod is None:
                continue  # a relative import outside a package (a script) cannot load the package
            names.add(mod)
            names.update(f"{mod}.{alias.name}" for alias in node.names if alias.name != "*")
    return names


def _from_module(node: ast.ImportFrom, this: str | None, is_package: bool) -> str | None:
    """The absolute module name of a ``from ... import`` statement (None: relative, outside a package)."""
    if not node.level:
        return node.module
    if this is None:
        return None
    base = this.split(".") if is_package else this.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def lazy_table(tree: ast.Module, name: str) -> dict[str, str] | None:
    """The module-level ``_LAZY`` table of package ``name``'s ``__init__`` (None if it has none).

    Raises
    ------
    ValueError
        ``_LAZY`` is not a literal dict of strings, or the ``__init__``
        defines a module-level ``__getattr__`` without it.
    """
    table, getattr_def = None, False
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
        if any(isinstance(t, ast.Name) and t.id == "_LAZY" for t in targets):
            try:
                table = ast.literal_eval(node.value)
            except (ValueError, TypeError, SyntaxError):
                table = None
            if not (isinstance(table, dict) and all(isinstance(k, str) and isinstance(v, str)
                                                    for k, v in table.items())):
                raise ValueError(f"{name}: _LAZY must be a literal dict of strings (name -> module)")
        getattr_def |= isinstance(node, ast.FunctionDef) and node.name == "__getattr__"
    if getattr_def and table is None:
        raise ValueError(f"{name}: a module-level __getattr__ needs a _LAZY table (cohesive.study.codedeps)")
    return table


def lazy_targets(tree: ast.AST, lazy: Mapping, this: str | None = None, is_package: bool = False) -> set[str]:
    """The lazily exported submodules that the import statements in ``tree`` can reach.

    ``lazy`` maps a package to its ``_LAZY`` table; the rule is that of the
    module docstring: a name imported from a package brings its own target,
    a star import or a statement that binds a package object all of them.
    """
    out = set()

    def whole(pkg):
        out.update(lazy.get(pkg, {}).values())

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                # without ``as`` the top-level name is bound, and every package on the path is reachable
                for p in (_with_parents(alias.name) if alias.asname is None else [alias.name]):
                    whole(p)
        elif isinstance(node, ast.ImportFrom):
            mod = _from_module(node, this, is_package)
            if mod is None:
                continue
            for alias in node.names:
                if alias.name == "*":
                    whole(mod)
                    continue
                whole(f"{mod}.{alias.name}")  # a lazy package imported by name from its parent
                if alias.name in lazy.get(mod, {}):
                    out.add(lazy[mod][alias.name])
    return out


def _direct(names, files) -> frozenset[str]:
    """The package modules among ``names``, each with its parent packages."""
    return frozenset(p for n in names for p in _with_parents(n) if p in files)


@lru_cache(maxsize=8)
def _graph(src: str, package: str, stamp: tuple) -> ImportGraph:
    src_path = Path(src)
    files = {module_name(p, src_path): p for p in sorted((src_path / package).rglob("*.py"))}
    trees = {name: ast.parse(path.read_bytes(), filename=str(path)) for name, path in files.items()}
    lazy = {}
    for name, path in files.items():
        table = lazy_table(trees[name], name) if path.name == "__init__.py" else None
        if table is not None:
            missing = sorted(set(table.values()) - set(files))
            if missing:
                raise ValueError(f"{name}: _LAZY names modules that do not exist: {missing}")
            lazy[name] = MappingProxyType(dict(table))
    imports = {}
    for name, path in files.items():
        is_package = path.name == "__init__.py"
        found = _direct(imported_names(trees[name], name, is_package), files)
        found |= _direct(lazy_targets(trees[name], lazy, name, is_package), files)
        imports[name] = frozenset((found | set(_with_parents(name)[:-1])) - {name})
    return ImportGraph(src_path, MappingProxyType(files), MappingProxyType(imports), MappingProxyType(lazy))


def import_graph(src=SRC, package: str = PACKAGE) -> ImportGraph:
    """The :class:`ImportGraph` of ``package`` under ``src`` (re-read when a file changes)."""
    src = Path(src).resolve()
    stamp = tuple((str(p), p.stat().st_mtime_ns) for p in sorted((src / package).rglob("*.py")))
    return _graph(str(src), package, stamp)


def script_modules(script, src=SRC, package: str = PACKAGE) -> list[str]:
    """Sorted names of the package modules ``script`` runs (it imports them, directly or not)."""
    graph = import_graph(src, package)
    tree = ast.parse(Path(script).read_bytes(), filename=str(script))
    direct = _direct(imported_names(tree), graph.files) | _direct(lazy_targets(tree, graph.lazy), graph.files)
    return sorted(graph.closure(direct))


def script_sources(script, src=SRC, package: str = PACKAGE, relative_to=None) -> list[str]:
    """The source files of :func:`script_modules`, as paths relative to ``relative_to`` (default: absolute).

    Relative to the Snakemake working directory, the recorded input set of a
    job does not change when the checkout is moved together with its results.
    """
    graph = import_graph(src, package)
    paths = [graph.files[m] for m in script_modules(script, src, package)]
    if relative_to is None:
        return [str(p) for p in paths]
    return [os.path.relpath(p, relative_to) for p in paths]
