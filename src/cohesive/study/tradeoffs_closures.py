"""Closure trade-off: closure error against design size (``results/tradeoffs/learning_curve.csv``)."""
from __future__ import annotations

import numpy as np
import pandas as pd


def learning_curve(points: pd.DataFrame, specs, sizes, seed: int, holdout: float = 0.2) -> pd.DataFrame:
    """Each closure's error against the number of design points it is fitted on.

    A fixed, seeded hold-out set (``holdout`` of the usable points) is kept
    out of every fit; the closure is refitted (no bootstrap) on the first n
    points of a seeded permutation of the rest, for each n in ``sizes``.

    Returns
    -------
    pandas.DataFrame
        ``closure, target, form, n, n_holdout, cv_rms_rel, holdout_rms_rel,
        holdout_max_rel`` (relative errors in the closure's own target).
    """
    from dataclasses import replace

    from cohesive.closures.fit import fit, select

    rows = []
    for spec in specs:
        x, y, mask, _ = select(points, spec)
        perm = np.random.default_rng(seed).permutation(np.flatnonzero(mask))
        n_test = max(1, int(round(holdout * perm.size)))
        test, pool = perm[:n_test], perm[n_test:]
        for n in sizes:
            if n > pool.size:
                continue
            closure, _ = fit(replace(spec, bootstrap=0), points.iloc[np.sort(pool[:n])])
            rel = closure.dimensionless(x[test]) / y[test] - 1.0
            rows.append({
                "closure": spec.name, "target": spec.target, "form": spec.form, "n": int(n), "n_holdout": int(n_test),
                "cv_rms_rel": closure.metrics["cv_rms_rel"], "holdout_rms_rel": float(np.sqrt(np.mean(rel**2))),
                "holdout_max_rel": float(np.max(np.abs(rel))),
            })  # fmt: skip
    return pd.DataFrame(rows)
