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

from cohesive._numba_cache import (  # noqa: F401  (public: README, tests)
    NUMBA_CACHE_KEEP_DAYS,
    configure_numba_cache,
    numba_cache_root,
    prune_numba_cache,
    source_digest,
)

__version__ = "0.1.0"

configure_numba_cache()
