"""Learning curve: each closure's error against the number of design points."""
import logging

import pandas as pd

from cohesive.study import pipeline
from cohesive.study import tradeoffs_closures as tradeoffs
from cohesive.study.plotting import tradeoffs as plots
from cohesive.closures import ClosureSpec

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
spec = snakemake.params.spec
specs = [ClosureSpec.from_config(name, cfg) for name, cfg in snakemake.params.closures.items()]
points = pd.read_parquet(snakemake.input.points)
table = tradeoffs.learning_curve(points, specs, [int(n) for n in spec["sizes"]], int(spec["seed"]))
table.insert(0, "study", spec["study"])
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
plots.plot_learning_curve(table, snakemake.output.figure)  # PNG + PDF, each atomically
