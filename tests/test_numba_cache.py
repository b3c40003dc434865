"""The numba cache is keyed by the package source, also under NUMBA_CACHE_DIR (issue 17)."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import cohesive

PACKAGE = Path(cohesive.__file__).parent
# e of the example; the integrator kernel calls jkr.scaled_break_point
SCRIPT = (
    "import numba\n"
    "from cohesive.integrator import collide\n"
    "r = collide(0.0025, 2.618e-4, 3.733e9, 0.37, 1e-6, 0.01, partner=False)\n"
    "print(repr(r.e), numba.config.CACHE_DIR)\n"
)


def _copy_package(dest: Path) -> Path:
    shutil.copytree(PACKAGE, dest / "cohesive", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return dest / "cohesive"


def _run(pkg_parent: Path, cache: Path):
    env = dict(os.environ, PYTHONPATH=str(pkg_parent), NUMBA_CACHE_DIR=str(cache))
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True)
    e, folder = out.stdout.split()
    return float(e), Path(folder)


def test_digest_sees_paths_contents_and_versions(tmp_path):
    for pkg in ("a", "b"):
        (tmp_path / pkg).mkdir()
    (tmp_path / "a" / "util.py").write_text("X = 1\n")
    (tmp_path / "b" / "util.py").write_text("X = 2\n")
    d0 = cohesive.source_digest(tmp_path)
    assert d0 == cohesive.source_digest(tmp_path)
    # the same files, contents swapped between the two packages
    (tmp_path / "a" / "util.py").write_text("X = 2\n")
    (tmp_path / "b" / "util.py").write_text("X = 1\n")
    d1 = cohesive.source_digest(tmp_path)
    # a module moved to another package, content unchanged
    (tmp_path / "b" / "util.py").rename(tmp_path / "a" / "other.py")
    d2 = cohesive.source_digest(tmp_path)
    assert len({d0, d1, d2}) == 3


def test_cache_folder_under_user_root(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert cohesive.numba_cache_root() == tmp_path / "cohesive"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cohesive.numba_cache_root() == tmp_path / "xdg" / "cohesive" / "numba"


def test_prune_keeps_recent_and_foreign_folders(tmp_path):
    old, recent, keep = (tmp_path / h for h in ("0" * 16, "1" * 16, "2" * 16))
    foreign = tmp_path / "not-a-hash"
    for d in (old, recent, keep, foreign):
        d.mkdir()
        (d / ".last-used").touch()
    os.utime(old / ".last-used", (0, 0))
    os.utime(foreign / ".last-used", (0, 0))
    os.utime(keep / ".last-used", (0, 0))
    assert cohesive.prune_numba_cache(tmp_path, keep.name) == [old]
    assert recent.exists() and keep.exists() and foreign.exists() and not old.exists()


@pytest.mark.slow
def test_edit_of_callee_module_recompiles_with_filled_numba_cache_dir(tmp_path):
    pkg = _copy_package(tmp_path / "src")
    cache = tmp_path / "shared-cache"
    e_before, folder_before = _run(pkg.parent, cache)
    assert folder_before.parent == cache / "cohesive"
    assert any(folder_before.rglob("*.nbi")), "the first run filled the cache"
    # move the pull-off point, in the callee module only (the kernel's own file is untouched)
    jkr = pkg / "physics" / "jkr.py"
    text = jkr.read_text()
    assert text.count("return (0.75 * g) ** (1.0 / 3.0)") == 1
    jkr.write_text(text.replace("return (0.75 * g) ** (1.0 / 3.0)", "return (0.7 * g) ** (1.0 / 3.0)"))
    e_after, folder_after = _run(pkg.parent, cache)
    assert folder_after != folder_before and folder_after.parent == cache / "cohesive"
    assert folder_before.exists(), "the other hash folder is kept (pruned only when unused for a month)"
    assert abs(e_after - e_before) > 1e-4, (e_before, e_after)


def test_cache_index_update_waits_for_the_lock(tmp_path):
    import fcntl
    import threading

    from numba.core.caching import IndexDataCacheFile

    assert cohesive.lock_cache_index_updates()
    cache = IndexDataCacheFile(str(tmp_path), "kernel-1.py311", "stamp")
    lock = open(tmp_path / "kernel-1.py311.nbi.lock", "a")
    fcntl.flock(lock, fcntl.LOCK_EX)  # another process adding an entry
    worker = threading.Thread(target=cache.save, args=(("sig",), {"code": 1}))
    worker.start()
    worker.join(0.5)
    assert worker.is_alive() and not (tmp_path / "kernel-1.py311.nbi").exists()
    lock.close()
    worker.join(10)
    assert not worker.is_alive() and cache.load(("sig",)) == {"code": 1}
