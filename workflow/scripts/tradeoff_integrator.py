"""Integrator trade-off: cost against error for every method and knob."""
import logging

import pandas as pd

from cohesive.study import pipeline
from cohesive.study import tradeoffs_integrator as tradeoffs
from cohesive.study.plotting import tradeoffs as plots

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(1)  # the costs are per core
spec = snakemake.params.spec
options = {k: v for k, v in snakemake.params.integrator.items() if k in ("dissipation", "break_point")}
design = pd.read_parquet(snakemake.input.design)
sample = design[design["design"] == "impulse"].sample(n=min(int(spec["size"]), int((design["design"] == "impulse").sum())),
                                                     random_state=int(spec["seed"])).sort_values("point")
settings = tradeoffs.default_settings(spec["rk4_steps"], spec["rtols"], spec.get("paper", True), options)
table = tradeoffs.integrator_tradeoff(sample, settings, repeats=int(spec.get("repeats", 3)), options=options)
table.insert(0, "study", spec["study"])
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
plots.plot_integrator_tradeoff(table, tradeoffs.pareto_front(table), snakemake.output.figure)  # PNG + PDF, each atomically
