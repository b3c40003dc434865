"""Snakemake's scheduler re-evaluations, coalesced (the main process's CPU).

Snakemake (seen in 9.27) arms a ``threading.Timer`` at the end of every
scheduling pass that found ready jobs whenever a job rate limit is set, and
one always is (``--max-jobs-per-timespan``, default ``100/1s``).  The timer's
firing runs another pass, which arms another timer.  Every pass started by
something else (a job finishing) starts one more such chain, and chains never
merge: while jobs wait for a free core, the passes per second grow with the
number of jobs finished so far.  A 60-job toy workflow went from 3 passes per
second to 57; in the default pipeline (179 jobs then) the main process spent
402 s of CPU against 1 475 s in all the jobs together, most of it re-walking
the ready jobs and their inputs (docs/pipeline.md, Performance).

:func:`coalesce_reevaluations` replaces that method by one that keeps at most
one re-evaluation pending.  The rate limit is still re-checked within one
timespan of every pass, as before; only the duplicates are dropped.  The
timer is a daemon thread, so a pending one no longer delays the exit.  If
Snakemake's internals differ from what the replacement expects, nothing is
replaced and the workflow runs as it would without this module.
"""
from __future__ import annotations

import inspect
import threading

#: marks the replacement (a second call replaces nothing)
_MARK = "_cohesive_coalesced"


def _coalesced(self, delay) -> None:
    """Arm a re-evaluation in ``delay`` seconds unless one is pending (JobScheduler method)."""
    lock = self.__dict__.setdefault("_cohesive_reevaluation_lock", threading.Lock())

    def fire():
        # clear the mark before waking the scheduler: the pass this release starts arms the next one
        with lock:
            self._cohesive_reevaluation = None
        self._open_jobs.release()

    with lock:
        if getattr(self, "_cohesive_reevaluation", None) is not None:
            return
        timer = threading.Timer(delay, fire)
        timer.daemon = True
        self._cohesive_reevaluation = timer
        timer.start()


setattr(_coalesced, _MARK, True)


def coalesce_reevaluations(scheduler_class=None) -> bool:
    """Replace ``JobScheduler._schedule_reevalutation`` (sic) by :func:`_coalesced`.

    Parameters
    ----------
    scheduler_class : type, optional
        The class to patch (default: Snakemake's ``JobScheduler``; tests pass their own).

    Returns
    -------
    bool
        True if the method is (now) the coalescing one; False if Snakemake has no
        such method or its signature is not ``(self, delay)`` (then nothing changes).
    """
    if scheduler_class is None:
        try:
            from snakemake.scheduling.job_scheduler import JobScheduler as scheduler_class
        except ImportError:
            return False
    original = getattr(scheduler_class, "_schedule_reevalutation", None)
    if original is None:
        return False
    if getattr(original, _MARK, False):
        return True
    if list(inspect.signature(original).parameters) != ["self", "delay"]:
        return False
    scheduler_class._schedule_reevalutation = _coalesced
    return True


__all__ = ["coalesce_reevaluations"]
