"""Library side of the workflow scripts: atomic io, logging, threads, provenance digests.

Workflow scripts (``workflow/scripts/*.py``) only map the ``snakemake``
object onto these functions and the library.  All files are written
atomically (:mod:`cohesive.atomic`: a new file in the target directory is
renamed over the target, so an interrupted job never leaves a
complete-looking partial file).  What the Snakefile itself needs at parse
time (config checks, chunk counts, rule inputs) is in
:mod:`cohesive.study.snakefile`; this module stays small because every
script imports it, so every rule reruns when it changes.
"""
from __future__ import annotations

import hashlib
import logging
from pathlib import Path

from cohesive.atomic import atomic_write, write_table, write_text

__all__ = ["atomic_write", "write_table", "write_text", "benchmark_summary", "setup_logging", "set_threads",
           "code_digest"]
log = logging.getLogger(__name__)


# ----------------------------------------------------------------- logging
def benchmark_summary(directory):
    """Per-rule summary of Snakemake ``benchmark:`` files under ``directory`` (first path part = rule).

    Returns a pandas DataFrame with columns rule, jobs, total_s, max_s,
    max_rss_MB (wall seconds and peak memory of the jobs).
    """
    import pandas as pd  # here: a chunk job imports this module and must stay without pandas

    rows = []
    for f in sorted(Path(directory).rglob("*.tsv")):
        d = pd.read_csv(f, sep="\t")
        rule = f.relative_to(directory).parts[0].removesuffix(".tsv")
        rows.append({"rule": rule, "s": float(d["s"].iloc[-1]), "rss": float(pd.to_numeric(d["max_rss"], errors="coerce").iloc[-1])})
    df = pd.DataFrame(rows, columns=["rule", "s", "rss"])
    return (df.groupby("rule").agg(jobs=("s", "size"), total_s=("s", "sum"), max_s=("s", "max"),
                                   max_rss_MB=("rss", "max"))
            .sort_values("total_s", ascending=False).round(1).reset_index())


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


def code_digest(paths) -> str:
    """Short SHA-256 of the source files ``paths`` (a rule's ``input.code``), for provenance records.

    Each file counts by its path below ``src/`` and its content, so the digest
    does not depend on where the checkout lies.
    """
    h = hashlib.sha256()
    for p in sorted(Path(p) for p in paths):
        parts = p.resolve().parts
        below = parts[len(parts) - parts[::-1].index("src"):] if "src" in parts else parts[-1:]
        h.update("/".join(below).encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]
