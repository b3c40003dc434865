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
