"""The coalesced scheduler re-evaluations (cohesive.study.scheduling): at most one pending,
always one armed after a pass, daemon timers, and the installed Snakemake is the one patched."""
import threading
import time

from cohesive.study import scheduling


class FakeScheduler:
    """What the replacement touches of Snakemake's JobScheduler: ``_open_jobs``."""

    def __init__(self):
        self._open_jobs = threading.Semaphore(0)

    def _schedule_reevalutation(self, delay):  # Snakemake's behaviour: one new timer per call
        threading.Timer(delay, self._open_jobs.release).start()


def _releases(sem):
    n = 0
    while sem.acquire(blocking=False):
        n += 1
    return n


def test_one_reevaluation_pending_however_often_it_is_asked_for():
    class S(FakeScheduler):
        pass

    assert scheduling.coalesce_reevaluations(S)
    s = S()
    for _ in range(20):  # twenty passes within one timespan (jobs finishing)
        s._schedule_reevalutation(0.05)
    assert s._cohesive_reevaluation.daemon  # a pending timer must not delay Snakemake's exit
    time.sleep(0.3)
    assert _releases(s._open_jobs) == 1  # Snakemake's own method: 20
    # the pass that release starts arms the next one (the rate limit is still re-checked)
    s._schedule_reevalutation(0.05)
    time.sleep(0.3)
    assert _releases(s._open_jobs) == 1


def test_nothing_is_replaced_when_the_method_is_not_the_expected_one():
    class Renamed:
        def _schedule_reevaluation(self, delay):
            pass

    class OtherSignature:
        def _schedule_reevalutation(self, delay, extra):
            pass

    assert not scheduling.coalesce_reevaluations(Renamed)
    assert not scheduling.coalesce_reevaluations(OtherSignature)
    assert OtherSignature._schedule_reevalutation.__name__ == "_schedule_reevalutation"


def test_installed_snakemake_is_patched():
    """If this fails, Snakemake changed its scheduler: check whether the timer chains are gone
    (docs/pipeline.md, Performance) and drop or adapt cohesive.study.scheduling."""
    from snakemake.scheduling.job_scheduler import JobScheduler

    assert scheduling.coalesce_reevaluations()
    assert scheduling.coalesce_reevaluations()  # idempotent
    assert getattr(JobScheduler._schedule_reevalutation, "_cohesive_coalesced", False)
