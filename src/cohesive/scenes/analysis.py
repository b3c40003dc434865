"""What the scenes' collisions look like: impact-speed distributions, sticking
thresholds and the energy budget (issue 12, items 3-4; docs/scenes.md, section 4).

* :func:`impact_table` -- histograms of the normal approach speed vn [m/s]
  (log bins) and the impact parameter b/(r_i + r_j) = vt/sqrt(vn^2 + vt^2)
  (linear bins) of every particle-particle collision, per (provider, gamma)
  (``results/scenes/<scene>/impact_speeds.csv``);
* :func:`sticking_speeds` -- each provider's largest sticking normal speed
  for a head-on collision of two primary particles (Eq. 12);
* :func:`energy_table` -- the run summaries' kinetic-energy bookkeeping,
  averaged over seeds (``results/scenes/<scene>/energy.csv``).

The share of collisions outside a provider's fitted region is the
``out_of_range_fraction`` of the scene tables (the engine's in-range flag).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from cohesive.providers import Provider, provider_outcome
from cohesive.scenes.common import Material

#: log-spaced bins of the normal approach speed [m/s], 5 per decade
VN_BINS = np.logspace(-7, 1, 41)
#: bins of the impact parameter b/(r_i + r_j)
B_BINS = np.linspace(0.0, 1.0, 21)
IMPACT_COLUMNS = ["provider", "gamma", "quantity", "bin_low", "bin_high", "count", "fraction"]
ENERGY_KEYS = ("ke_start", "ke_end", "dissipated_collisions", "dissipated_walls", "injected_merges",
               "removed_merges", "max_collision_gain", "other_work")


def impact_parameter(vn, vt):
    """b/(r_i + r_j) of a collision from its normal and tangential approach speeds [m/s]."""
    vn = np.asarray(vn, dtype=float)
    vt = np.asarray(vt, dtype=float)
    return vt / np.sqrt(vn * vn + vt * vt)


def histogram_rows(provider, gamma, vn, b):
    """Rows of :data:`IMPACT_COLUMNS` for one (provider, gamma); speeds outside the bins are clipped
    into the end bins (so the counts add up to the number of collisions)."""
    rows = []
    n = max(1, len(vn))
    lo, hi = VN_BINS[0], VN_BINS[-1]
    for q, x, bins in (("vn", np.clip(vn, lo, hi * (1 - 1e-12)), VN_BINS), ("impact_parameter", b, B_BINS)):
        c, _ = np.histogram(x, bins=bins)
        for k in range(len(c)):
            rows.append({"provider": provider, "gamma": float(gamma), "quantity": q, "bin_low": bins[k],
                         "bin_high": bins[k + 1], "count": int(c[k]), "fraction": c[k] / n})
    return rows


def impact_table(run_jsons, run_npzs):
    """Histograms of vn and b of every particle-particle collision of every (provider, gamma) ensemble.

    Parameters
    ----------
    run_jsons, run_npzs : list of path
        The ensembles' run files (``runs/<provider>_g<i>.json`` / ``.npz``, same order).
    """
    rows = []
    for pj, pz in zip(run_jsons, run_npzs):
        d = json.loads(Path(pj).read_text())
        z = np.load(pz)
        vn, vt = [], []
        for r in d["runs"]:
            s = f"s{r['seed']}"
            pp = z[f"{s}_j"] >= 0
            vn.append(z[f"{s}_vn"][pp])
            vt.append(z[f"{s}_vt"][pp])
        vn = np.concatenate(vn) if vn else np.zeros(0)
        vt = np.concatenate(vt) if vt else np.zeros(0)
        rows += histogram_rows(d["provider"], d["gamma"], vn, impact_parameter(vn, vt))
    return pd.DataFrame(rows, columns=IMPACT_COLUMNS)


def sticking_speed(provider: Provider, material: Material, gamma, v_min=1e-7, v_max=10.0, n=161):
    """Largest normal speed v0 [m/s] in [v_min, v_max] at which two primary particles agglomerate
    head-on (J_c >= e_m m* v0, Eq. 12); nan if none does, v_max if all do.  Root by Brent's method."""
    from cohesive.scenes.pair import largest_sticking

    R, m, E = 0.5 * material.radius, 0.5 * material.mass, material.E_eff
    kind, ip, fp = provider.kernel_arrays()
    ip = np.asarray(ip, dtype=np.int64) if len(ip) else np.zeros(1, dtype=np.int64)
    fp = np.asarray(fp, dtype=np.float64) if len(fp) else np.zeros(1)

    def margin(v):
        e_m, J_c, _, _ = provider_outcome(kind, ip, fp, R, m, E, float(gamma), material.A, float(v))
        return J_c - e_m * m * v if np.isfinite(J_c) else 1.0

    if gamma <= 0:
        return float("nan")
    return largest_sticking(margin, np.geomspace(v_min, v_max, n), xtol=1e-14)


def sticking_table(providers, material, gammas):
    """``provider, gamma, v_stick`` [m/s] of every provider and gamma (:func:`sticking_speed`)."""
    return pd.DataFrame([{"provider": oc.name, "gamma": float(g), "v_stick": sticking_speed(oc, material, g)}
                         for oc in providers for g in gammas])


def energy_table(run_jsons):
    """Seed means of the energy bookkeeping of each (provider, gamma) ensemble [J].

    Columns ``provider, gamma, seeds`` and :data:`ENERGY_KEYS`, plus
    ``merge_to_dissipation`` (injected_merges / dissipated_collisions) and
    ``budget_residual`` = |other_work| / ke_start (round-off where no drag
    or body force acts: clouds, pair).
    """
    rows = []
    for p in run_jsons:
        d = json.loads(Path(p).read_text())
        runs = d["runs"]
        row = {"provider": d["provider"], "gamma": d["gamma"], "seeds": len(runs)}
        for k in ENERGY_KEYS:
            row[k] = float(np.mean([r[k] for r in runs]))
        with np.errstate(divide="ignore", invalid="ignore"):
            row["merge_to_dissipation"] = row["injected_merges"] / row["dissipated_collisions"] \
                if row["dissipated_collisions"] > 0 else float("nan")
        row["budget_residual"] = abs(row["other_work"]) / row["ke_start"] if row["ke_start"] > 0 else float("nan")
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["provider", "gamma"]).reset_index(drop=True)
