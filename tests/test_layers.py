"""The package's layers: a lower layer never imports a higher one (README, src/cohesive/__init__.py).

    {atomic, _numba_cache} < physics < integrator < closures < {hardsphere, providers, collision_map} < scenes < study < cli

Read from the source with ``ast`` (cohesive.study.codedeps): every import
statement counts, at module level or inside a function.  A new top-level
module or package fails here until it is given a layer.
"""

from pathlib import Path

import pytest

from cohesive.study import codedeps

ROOT = Path(__file__).resolve().parents[1]

#: rank of each top-level module or package of ``cohesive`` (equal ranks may import each other)
LAYERS = {"atomic": 0, "_numba_cache": 0, "physics": 1, "integrator": 2, "closures": 3, "hardsphere": 4, "providers": 4,
          "collision_map": 4, "scenes": 5, "study": 6, "cli": 7}
#: imports that break the layering today, each with the change that removes it
KNOWN: dict = {}


def layer(module: str) -> int:
    parts = module.split(".")
    if len(parts) == 1:  # cohesive/__init__.py: the root, with the base utilities below everything
        return 0
    if parts[1] not in LAYERS:
        pytest.fail(f"{module}: top-level part {parts[1]!r} has no layer; add it to LAYERS in tests/test_layers.py")
    return LAYERS[parts[1]]


def violations(graph):
    return {(m, d) for m, deps in graph.imports.items() for d in deps if layer(d) > layer(m)}


def test_lower_layers_never_import_higher_ones():
    graph = codedeps.import_graph()
    assert len(graph.files) > 30  # the package was found
    found = violations(graph)
    assert found <= KNOWN.keys(), sorted(found - KNOWN.keys())


def test_known_exceptions_still_exist():
    """An exception that has been fixed must leave KNOWN, so that it cannot come back unnoticed."""
    gone = KNOWN.keys() - violations(codedeps.import_graph())
    assert not gone, f"fixed, remove from KNOWN: {sorted(gone)}"


def test_the_check_sees_function_level_and_relative_imports(tmp_path):
    """The layer check itself: a function-level import of a higher layer and a relative one are caught."""
    pkg = tmp_path / "cohesive"
    for d in ("physics", "study"):
        (pkg / d).mkdir(parents=True)
        (pkg / d / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "study" / "tables.py").write_text("X = 1\n")
    (pkg / "physics" / "jkr.py").write_text("def f():\n    from cohesive.study.tables import X\n    return X\n")
    (pkg / "physics" / "hertz.py").write_text("from ..study import tables\n")
    (pkg / "physics" / "ok.py").write_text("from . import jkr\nimport cohesive.physics.hertz\n")
    graph = codedeps.import_graph(tmp_path)
    assert violations(graph) == {("cohesive.physics.jkr", "cohesive.study"), ("cohesive.physics.jkr", "cohesive.study.tables"),
                                 ("cohesive.physics.hertz", "cohesive.study"),
                                 ("cohesive.physics.hertz", "cohesive.study.tables")}
    assert graph.imports["cohesive.physics.ok"] == {"cohesive", "cohesive.physics", "cohesive.physics.jkr",
                                                    "cohesive.physics.hertz"}


def test_readme_layout_names_every_package_and_module():
    """The README's Layout block describes the current tree: every package and module is named there."""
    import re

    text = (ROOT / "README.md").read_text()
    block = text[text.index("## Layout"):]
    block = block[block.index("```") + 3:]
    block = block[: block.index("```")]
    words = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", block))
    pkg = ROOT / "src" / "cohesive"
    missing = []
    for path in sorted(pkg.rglob("*.py")):
        rel = path.relative_to(pkg)
        for d in rel.parts[:-1]:
            if f"{d}/" not in block:
                missing.append(f"{d}/")
        if path.stem not in ("__init__", "__main__") and path.stem not in words:
            missing.append(str(rel))
    assert not missing, f"not in the README's Layout section: {sorted(set(missing))}"
