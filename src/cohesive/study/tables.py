"""Tables: closure parameters and metrics, and the printed Eqs. 34/37 next to our refits."""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.closures.fit import select
from cohesive.closures.printed import paper_closures
from cohesive.closures.spec import ClosureSpec

DIM = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")

def _errors(y, pred):
    rel = (pred - y) / y
    lr = np.log10(pred / y)
    return {"n": int(y.size), "rms_rel": float(np.sqrt(np.mean(rel**2))), "max_rel": float(np.max(np.abs(rel))),
            "median_ratio": float(np.median(pred / y)), "rms_log10": float(np.sqrt(np.mean(lr**2)))}


def paper_comparison(points: pd.DataFrame, study: str, refits: list) -> pd.DataFrame:
    """Printed Eqs. 34 (readings A, B) and 37 and our refits evaluated on one study's points.

    Each closure is scored on the points its target uses (J_c: separated
    impulse points; e_m: restitution points), on all of them and on those
    inside the printed range.  Reading A is (Pi1^0.6172, Pi2^0.3706),
    reading B (Pi1^0.3706, Pi2^0.6172).
    """
    rows = []
    printed = {c.name: c for c in paper_closures()}
    for c in list(printed.values()) + list(refits):
        # the points a closure of this target is scored on (same selection as its fit, no `where`)
        spec = ClosureSpec.from_config(c.name, {"target": c.target, "form": c.form, "inputs": list(c.inputs),
                                                "scale": c.scale,
                                                "points": "restitution" if c.target == "e_m" else "impulse"})
        x, y, mask, _ = select(points, spec)
        if not mask.any():
            continue
        pred = c.dimensionless(x[mask])
        ref = printed["eq34_reading_A" if c.target == "J_c" else "eq37_printed"]
        sel = points.loc[mask]
        inside = ~ref.out_of_range(ref.input_matrix(*(sel[k].to_numpy(float) for k in DIM)))
        row = {"study": study, "closure": c.name, "target": c.target, "form": c.form,
               "kind": "printed" if c.name in printed else "refit", **_errors(y[mask], pred),
               "n_in_printed_range": int(inside.sum())}
        if inside.any():
            e = _errors(y[mask][inside], pred[inside])
            row.update({f"{k}_in_printed_range": v for k, v in e.items() if k != "n"})
        rows.append(row)
    df = pd.DataFrame(rows)
    j = df[df["closure"].str.startswith("eq34")].set_index("closure")["rms_log10"]
    if len(j) == 2:
        df["supported_eq34_reading"] = "A" if j["eq34_reading_A"] < j["eq34_reading_B"] else "B"
    return df


def closure_tables(closures: list) -> tuple:
    """(closures.csv rows, closure_metrics.csv rows) for a list of fitted closures."""
    prow, mrow = [], []
    for c in closures:
        study = c.metadata.get("study", "")
        for k, v in c.parameters:
            ci = c.ci95.get(k, [np.nan, np.nan])
            prow.append({"study": study, "closure": c.name, "target": c.target, "form": c.form, "parameter": k,
                         "value": v, "stderr": c.stderr.get(k, np.nan),
                         "uncertainty": c.metadata.get("uncertainty", {}).get(k, np.nan),
                         "ci95_low": ci[0], "ci95_high": ci[1]})
        m = {k: c.metrics[k] for k in ("n", "r2", "rms_rel", "max_rel", "cv_rms_rel")}
        r = {"study": study, "closure": c.name, "target": c.target, "form": c.form, "inputs": " ".join(c.inputs), **m}
        if "degree" in c.metadata:
            r["degree"] = c.metadata["degree"]
        for n, lo, hi in c.validity:
            r[f"{n}_min"], r[f"{n}_max"] = lo, hi
        mrow.append(r)
    return pd.DataFrame(prow), pd.DataFrame(mrow)


