"""Cost and accuracy of every integrator method, one process, one core.

Workloads: the paper's Section 6 grid (88 collisions) and a random
log-uniform Pi sample (default 400 collisions, 2-4 decades around the
paper's ranges).  Reference: the default method at rtol = 1e-14, itself
checked against scipy's solve_ivp (DOP853, rtol = 1e-12) on a subsample.
Prints microseconds per collision, max relative errors, and the speed
ratios against ``paper`` and against ``solve_ivp`` measured in this run.

    python benchmarks/bench_collision.py [--n 400] [--csv out.csv]
"""
import argparse
import os
import sys

import numba

from cohesive.study.performance import MethodSetting, measure, paper_section6_grid, random_pi_sample, run_setting


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=400, help="random Pi sample size")
    ap.add_argument("--n-ivp", type=int, default=12, help="points run through solve_ivp")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--csv", help="also write the table here")
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    settings = [
        MethodSetting("paper", "dt=t_est/1e4"),
        MethodSetting("rk4", "N=250", (("steps_per_hertz_time", 250.0),)),
        MethodSetting("rk4", "N=1000", (("steps_per_hertz_time", 1000.0),)),
        MethodSetting("rk4", "N=4000", (("steps_per_hertz_time", 4000.0),)),
        MethodSetting("default", "rtol=1e-8", (("rtol", 1e-8),)),
        MethodSetting("default", "rtol=1e-10 (default)", (("rtol", 1e-10),)),
        MethodSetting("default", "rtol=1e-12", (("rtol", 1e-12),)),
    ]
    reference = MethodSetting("default", "rtol=1e-14", (("rtol", 1e-14),))
    ivp = MethodSetting("solve_ivp", "DOP853 rtol=1e-12", (("rtol", 1e-12),))
    tables = []
    for name, df in (("section6_grid", paper_section6_grid()), ("random_pi", random_pi_sample(a.n, a.seed))):
        t = measure(df, settings, reference, repeats=3)
        sub = df.iloc[:: max(1, len(df) // a.n_ivp)].iloc[: a.n_ivp]
        t_ivp = measure(sub, [ivp, settings[5]], reference, repeats=1)
        t = __import__("pandas").concat([t, t_ivp.iloc[[0]]], ignore_index=True)
        t.insert(0, "workload", name)
        paper_us = t.loc[t.method == "paper", "us_per_collision"].iloc[0]
        ivp_us = t.loc[t.method == "solve_ivp", "us_per_collision"].iloc[0]
        t["speedup_vs_paper"] = paper_us / t["us_per_collision"]
        t["speedup_vs_solve_ivp"] = ivp_us / t["us_per_collision"]
        # per batch row, with the gamma = 0 partner
        _, row_t = run_setting(df, settings[5], repeats=3, partner=True)
        t.attrs["row_us"] = 1e6 * row_t
        tables.append(t)
        print(f"\n## {name} ({len(df)} collisions; solve_ivp on {len(sub)}); reference: default rtol=1e-14")
        cols = ["method", "setting", "us_per_collision", "evals_per_collision", "max_rel_err_J", "max_rel_err_e",
                "max_rel_err_t", "stuck_mismatch", "failed", "speedup_vs_paper", "speedup_vs_solve_ivp"]
        print(t[cols].to_markdown(index=False, floatfmt=".3g"))
        print(f"default per batch row incl. the gamma = 0 partner: {1e6 * row_t:.2f} us")
    if a.csv:
        out = __import__("pandas").concat(tables, ignore_index=True)
        tmp = a.csv + ".tmp"
        out.to_csv(tmp, index=False)
        os.replace(tmp, a.csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
