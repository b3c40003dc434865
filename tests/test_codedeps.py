"""The static import graph that decides which rules an edit reruns (cohesive.study.codedeps).

The workflow-level check (an edit of any module makes ``snakemake -n`` list
every rule whose script imports it) is in tests/test_workflow.py.
"""
import subprocess
import sys
import textwrap
from pathlib import Path

from cohesive.study import codedeps

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "workflow" / "scripts").glob("*.py"))


def _package(tmp_path, files):
    for rel, text in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(textwrap.dedent(text))
    return tmp_path


def test_every_kind_of_import_is_followed(tmp_path):
    src = _package(tmp_path, {
        "cohesive/__init__.py": "",
        "cohesive/atomic.py": "",
        "cohesive/physics/__init__.py": "",
        "cohesive/physics/jkr.py": "from cohesive.physics import hertz\n",   # a submodule by from-import
        "cohesive/physics/hertz.py": "import math\n",
        "cohesive/physics/unused.py": "",
        "cohesive/closures/__init__.py": "from cohesive.closures.model import Closure\n",  # re-export
        "cohesive/closures/model.py": "from .forms import f\nClosure = 1\n",  # relative
        "cohesive/closures/forms.py": "def f():\n    import cohesive.atomic\n",  # inside a function
        "cohesive/closures/kernel.py": "",
        "cohesive/study/__init__.py": "",
        "cohesive/study/tables.py": "try:\n    from cohesive.physics.jkr import x\nexcept ImportError:\n    pass\n",
    })
    script = src / "script.py"
    script.write_text("import pandas\nfrom cohesive.closures.kernel import evaluate\nif False:\n"
                      "    from cohesive.study import tables\n")
    mods = codedeps.script_modules(script, src)
    # kernel pulls closures/__init__ -> model -> forms -> atomic; tables pulls physics.jkr -> hertz
    assert mods == sorted(["cohesive", "cohesive.atomic", "cohesive.closures", "cohesive.closures.forms",
                           "cohesive.closures.kernel", "cohesive.closures.model", "cohesive.physics",
                           "cohesive.physics.hertz", "cohesive.physics.jkr", "cohesive.study",
                           "cohesive.study.tables"])
    files = codedeps.script_sources(script, src, relative_to=src)
    assert "cohesive/closures/__init__.py" in files and "cohesive/physics/unused.py" not in files
    g = codedeps.import_graph(src)
    assert g.importers("cohesive.physics.hertz") == {"cohesive.physics.jkr", "cohesive.study.tables"}


def test_graph_follows_edits(tmp_path):
    src = _package(tmp_path, {"cohesive/__init__.py": "", "cohesive/a.py": "", "cohesive/b.py": ""})
    script = src / "s.py"
    script.write_text("import cohesive.a\n")
    assert codedeps.script_modules(script, src) == ["cohesive", "cohesive.a"]
    (src / "cohesive" / "a.py").write_text("from cohesive import b\n")
    assert codedeps.script_modules(script, src) == ["cohesive", "cohesive.a", "cohesive.b"]


def test_static_graph_covers_what_each_script_really_imports():
    """Independent of the AST walk: run each script's import statements in a fresh (forked)
    interpreter and compare the cohesive modules Python loaded with the static set."""
    probe = textwrap.dedent("""
        import ast, json, os, sys
        import numpy, pandas, scipy, numba, matplotlib  # heavy third-party modules once, before forking
        out = {}
        for script in sys.argv[1:]:
            tree = ast.parse(open(script).read())
            code = compile(ast.Module([n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))], []),
                           script, "exec")
            r, w = os.pipe()
            if os.fork() == 0:
                os.close(r)
                exec(code, {"__name__": "probe"})
                os.write(w, json.dumps(sorted(m for m in sys.modules if m.split(".")[0] == "cohesive")).encode())
                os._exit(0)
            os.close(w)
            with os.fdopen(r) as fh:
                out[script] = json.loads(fh.read())
            os.wait()
        print(json.dumps(out))
    """)
    r = subprocess.run([sys.executable, "-c", probe, *map(str, SCRIPTS)], capture_output=True, text=True,
                       env={"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin", "HOME": str(Path.home())},
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    import json

    loaded = json.loads(r.stdout)
    assert len(loaded) == len(SCRIPTS) > 10
    for script in SCRIPTS:
        static = set(codedeps.script_modules(script, ROOT / "src"))
        assert loaded[str(script)], script.name
        assert set(loaded[str(script)]) <= static, (script.name, sorted(set(loaded[str(script)]) - static))


def test_rules_stay_lean():
    """Edits of one topic rerun only that topic's rules: the simulations never run closure or scene
    code, the closure rules no integrator or scene code, the integrator trade-offs no scene code."""
    def mods(name):
        return set(codedeps.script_modules(ROOT / "workflow" / "scripts" / f"{name}.py", ROOT / "src"))

    for s in ("simulate_chunk", "thresholds", "design", "warm_numba"):
        assert not {m for m in mods(s) if m.startswith(("cohesive.closures", "cohesive.scenes", "cohesive.hardsphere"))}, s
    for s in ("fit_closure", "closure_tables", "paper_comparison", "tradeoff_learning_curve"):
        assert not {m for m in mods(s) if m.startswith(("cohesive.integrator", "cohesive.scenes"))}, s
    for s in ("tradeoff_integrator", "tradeoff_extremes"):
        assert not {m for m in mods(s) if m.startswith(("cohesive.scenes", "cohesive.closures"))}, s
    root = codedeps.import_graph(ROOT / "src").closure(["cohesive"])  # what importing the package itself runs
    assert mods("combine_chunks") == root | {"cohesive.atomic", "cohesive.study", "cohesive.study.chunks",
                                             "cohesive.study.pipeline"}
    assert "cohesive.study.tables" in mods("closure_tables") & mods("paper_comparison")


LAZY_INIT = """
import importlib
from cohesive.maps.kernel import evaluate
_LAZY = {"make": "cohesive.maps.build", "Spec": "cohesive.maps.build", "report": "cohesive.maps.report"}


def __getattr__(name):
    return getattr(importlib.import_module(_LAZY[name]), name)
"""


def test_lazy_reexports_count_only_for_importers_of_their_names(tmp_path):
    src = _package(tmp_path, {
        "cohesive/__init__.py": "",
        "cohesive/maps/__init__.py": LAZY_INIT,
        "cohesive/maps/kernel.py": "def evaluate():\n    pass\n",
        "cohesive/maps/build.py": "from cohesive.maps.kernel import evaluate\nfrom cohesive import sampler\n",
        "cohesive/maps/report.py": "",
        "cohesive/sampler.py": "",
        "cohesive/scene.py": "from cohesive.maps import evaluate\n",          # eager name only
        "cohesive/study.py": "def f():\n    from cohesive.maps import make\n",  # one lazy name
    })
    base = ["cohesive", "cohesive.maps", "cohesive.maps.kernel"]
    build = ["cohesive.maps.build", "cohesive.sampler"]
    cases = {
        "from cohesive.maps.kernel import evaluate\n": base,
        "from cohesive.scene import x\n": base + ["cohesive.scene"],
        "from cohesive.study import f\n": base + build + ["cohesive.study"],
        "from cohesive.maps import Spec, evaluate\n": base + build,
        "from cohesive.maps import *\n": base + build + ["cohesive.maps.report"],
        "import cohesive.maps\n": base + build + ["cohesive.maps.report"],
        "import cohesive.maps.kernel\n": base + build + ["cohesive.maps.report"],  # binds cohesive -> maps
        "import cohesive.maps.kernel as k\n": base,
        "from cohesive import maps\n": base + build + ["cohesive.maps.report"],
    }
    for i, (text, want) in enumerate(cases.items()):
        script = src / f"s{i}.py"
        script.write_text(text)
        assert codedeps.script_modules(script, src) == sorted(want), text
    assert codedeps.import_graph(src).importers("cohesive.maps.build") == {"cohesive.study"}


def test_lazy_table_is_required_and_literal(tmp_path):
    import pytest

    src = _package(tmp_path, {"cohesive/__init__.py": "def __getattr__(name):\n    raise AttributeError(name)\n"})
    with pytest.raises(ValueError, match="_LAZY"):
        codedeps.import_graph(src)
    (src / "cohesive" / "__init__.py").write_text("_LAZY = dict(make='cohesive.b')\n")
    with pytest.raises(ValueError, match="literal"):
        codedeps.import_graph(src)
    (src / "cohesive" / "__init__.py").write_text("_LAZY = {'make': 'cohesive.b'}\n")
    with pytest.raises(ValueError, match="do not exist"):
        codedeps.import_graph(src)


def test_scene_jobs_do_not_run_the_map_builder():
    """The scenes evaluate maps (cmap, kernel, chebyshev) but never build one: an edit of the builder
    reruns the map rules only (collision_map.__init__ exports the builder's names lazily)."""
    def mods(name):
        return set(codedeps.script_modules(ROOT / "workflow" / "scripts" / f"{name}.py", ROOT / "src"))

    builder = {"cohesive.collision_map.build", "cohesive.collision_map.index", "cohesive.collision_map.sampling"}
    for s in ("scene_pair", "scene_clouds_run", "scene_channel_run", "scene_channel_flow", "scene_sensitivity_run",
              "warm_scenes", "warm_numba", "simulate_chunk", "thresholds"):
        assert not mods(s) & builder, (s, sorted(mods(s) & builder))
    assert {"cohesive.collision_map.kernel", "cohesive.collision_map.chebyshev"} <= mods("scene_pair")
    assert builder <= mods("collision_map_build")


def test_lazy_table_of_the_collision_map_resolves():
    """Every name of cohesive.collision_map._LAZY is defined by the module the table names."""
    import importlib

    import cohesive.collision_map as cm

    for name, target in cm._LAZY.items():
        assert getattr(cm, name) is getattr(importlib.import_module(target), name), name
    assert set(cm._LAZY) <= set(cm.__all__) <= set(dir(cm))
