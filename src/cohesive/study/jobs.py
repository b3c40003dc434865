"""What every workflow job does first and last: log to its rule's log, limit threads, write atomically.

Standard library only at import time (numba and threadpoolctl inside
:func:`set_threads`), so that a lean job (:mod:`cohesive.study.chunks`) does
not pay for pandas; :mod:`cohesive.study.pipeline` re-exports these names.
Every file is written atomically (:func:`atomic_write`): a temp file in the
target directory is renamed over the target, so an interrupted job never
leaves a complete-looking partial file.
"""
from __future__ import annotations

import logging
import os
import tempfile
from pathlib import Path


def atomic_write(path, writer) -> None:
    """Call ``writer(tmp_path)`` and rename the result onto ``path`` (same directory)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".tmp-{path.name}-")
    os.close(fd)
    try:
        writer(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text(path, text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    def _w(tmp):
        with open(tmp, "w") as fh:
            fh.write(text)
    atomic_write(path, _w)


def setup_logging(path) -> None:
    """Log INFO and above to ``path`` (the rule's ``log:`` file)."""
    logging.basicConfig(filename=str(path), level=logging.INFO, force=True,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.captureWarnings(True)


def set_threads(threads: int) -> None:
    """numba's and the BLAS thread counts from the rule's ``threads`` (Snakemake sets neither).

    Without the BLAS limit every parallel job starts one BLAS thread per core
    and they oversubscribe the machine (lstsq became ~10x slower under -j2).
    """
    import numba
    from threadpoolctl import threadpool_limits

    n = max(1, int(threads))
    numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))
    # kept alive for the job's lifetime: the limit holds while the returned object exists
    global _BLAS_LIMIT
    _BLAS_LIMIT = threadpool_limits(limits=n)


_BLAS_LIMIT = None
