"""cohesive: the cohesive impulse for the extended hard-sphere collision model.

Packages, lowest layer first (a layer imports only from layers below it)
-------------------------------------------------------------------------
physics      properties, Hertz scales, JKR relations, scaling, Pi groups, input checks
integrator   the soft-sphere collision integrator (numba)
closures     fitted algebraic models of collision outputs
hardsphere   the extended hard-sphere collision operators
providers    cohesion providers feeding the hard-sphere operators
scenes       two particles, two clouds, a particle-laden channel
study        designs, simulation runs, tables, figures, trade-off studies
cli          ``cohesive`` command line

Importing the package first keys numba's on-disk cache by the package source
(:func:`configure_numba_cache`, issue 17): numba notices an edit to a
kernel's own file, not to a kernel it calls in another module.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import sys
import time
from pathlib import Path

#: hash folders of the numba cache not used for this many days are removed
NUMBA_CACHE_KEEP_DAYS = 30
_HASH_LEN = 16
_STAMP = ".last-used"


def source_digest(package_root: Path | None = None) -> str:
    """Hash of everything that determines the compiled kernels.

    Every ``*.py`` file under the package, each by its path relative to the
    package root (so that ``a/util.py`` and ``b/util.py`` do not collide) and
    its content, and the numba, numpy and Python versions.  Returns the first
    16 hex digits of the SHA-256.
    """
    import numba
    import numpy

    root = Path(package_root or Path(__file__).parent)
    digest = hashlib.sha256()
    for part in (f"numba {numba.__version__}", f"numpy {numpy.__version__}", f"python {sys.version_info[:3]}"):
        digest.update(part.encode() + b"\0")
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix().encode()
        data = path.read_bytes()
        digest.update(b"%d:%s\0%d:" % (len(rel), rel, len(data)))
        digest.update(data)
    return digest.hexdigest()[:_HASH_LEN]


def numba_cache_root() -> Path:
    """Folder holding one numba-cache subfolder per source hash.

    ``$NUMBA_CACHE_DIR/cohesive`` when ``NUMBA_CACHE_DIR`` is set, else
    ``$XDG_CACHE_HOME/cohesive/numba`` (default ``~/.cache/cohesive/numba``).
    """
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user:
        return Path(user) / "cohesive"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "cohesive" / "numba"


def prune_numba_cache(root: Path, keep: str, max_age_days: float = NUMBA_CACHE_KEEP_DAYS) -> list:
    """Remove hash folders under ``root`` (other than ``keep``) unused for ``max_age_days``.

    "Used" is the modification time of the folder's ``.last-used`` stamp,
    refreshed by every import of the package.  Folders of other names are
    never touched.  Returns the removed paths.
    """
    removed = []
    limit = time.time() - 86400.0 * max_age_days
    try:
        entries = list(Path(root).iterdir())
    except OSError:
        return removed
    for d in entries:
        if d.name == keep or len(d.name) != _HASH_LEN or not d.is_dir():
            continue
        if any(c not in "0123456789abcdef" for c in d.name):
            continue
        stamp = d / _STAMP
        try:
            used = stamp.stat().st_mtime if stamp.exists() else d.stat().st_mtime
        except OSError:
            continue
        if used < limit:
            shutil.rmtree(d, ignore_errors=True)
            removed.append(d)
    return removed


def lock_cache_index_updates() -> bool:
    """Make numba's cache-index updates safe for concurrent processes.

    numba writes every cache file atomically (a uniquely named temporary
    file, then ``os.replace``), but adding an entry is load index -> pick the
    next free data-file number -> save index -> save data.  Two processes
    adding *different* signatures of one function at the same moment can
    pick the same number, and one index entry then names the other's
    compiled code.  This wraps that sequence in an exclusive ``flock`` on
    ``<index>.lock`` next to the index (NFS clients map it to POSIX locks;
    where the file system refuses locks it runs unlocked, as numba itself
    does).  Returns False if this numba has no such step to wrap.
    """
    try:
        import fcntl

        from numba.core.caching import IndexDataCacheFile
    except ImportError:  # pragma: no cover - non-POSIX or another numba layout
        return False
    original = IndexDataCacheFile.save
    if getattr(original, "_cohesive_locked", False):
        return True

    def save(self, key, data):
        try:
            fh = open(self._index_path + ".lock", "a")
        except (OSError, AttributeError):
            return original(self, key, data)
        with fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX)
            except OSError:
                pass
            return original(self, key, data)

    save._cohesive_locked = True
    IndexDataCacheFile.save = save
    return True


def configure_numba_cache() -> None:
    """Key numba's on-disk cache by :func:`source_digest`, under the user's cache root.

    numba invalidates a cached kernel when *its own* file changes, not when
    a kernel it calls (in another module) does; a stale cache would then
    silently run old physics.  A cache folder per source hash,
    ``numba_cache_root()/<hash>``, makes every edit recompile, with or
    without ``NUMBA_CACHE_DIR``.  Must run before any kernel module is
    imported: numba fixes a function's cache path when it is decorated.
    """
    import numba

    lock_cache_index_updates()
    root = numba_cache_root()
    digest = source_digest()
    folder = root / digest
    numba.config.CACHE_DIR = str(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        (folder / _STAMP).touch()
    except OSError:  # read-only cache root: numba then tries its other cache locations
        return
    prune_numba_cache(root, digest)



__version__ = "0.1.0"

configure_numba_cache()
