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
"""

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"


def _configure_numba_cache() -> None:
    """Key numba's on-disk cache by a hash of this package's source.

    numba invalidates a cached kernel when *its own* file changes, not when
    a kernel it calls (in another module) does; a stale cache would then
    silently run old physics.  A cache directory per source hash makes every
    edit recompile.  An explicit NUMBA_CACHE_DIR is respected.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    import numba

    digest = hashlib.sha1()
    for path in sorted(Path(__file__).parent.rglob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    numba.config.CACHE_DIR = str(base / "cohesive" / "numba" / digest.hexdigest()[:16])


_configure_numba_cache()
