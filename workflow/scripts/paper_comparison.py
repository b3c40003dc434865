"""Printed Eqs. 34 (both readings) and 37 next to our refits, per study."""
import logging

import pandas as pd

from cohesive.study import pipeline, tables
from cohesive.closures import Closure

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
refits = [Closure.load(p) for p in snakemake.input.refits]
parts = []
for study, path in zip(snakemake.params.studies, snakemake.input.points):
    mine = [c for c in refits if c.metadata.get("study") == study]
    parts.append(tables.paper_comparison(pd.read_parquet(path), study, mine))
df = pd.concat(parts, ignore_index=True)
logging.info("\n%s", df.to_string())
pipeline.write_table(df, snakemake.output[0])
