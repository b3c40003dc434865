"""Fit one closure to one study."""
import pandas as pd

from cohesive.study import pipeline
from cohesive.closures import ClosureSpec
from cohesive.closures.fit import fit

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
spec = ClosureSpec.from_config(snakemake.wildcards.closure, snakemake.params.spec)
points = pd.read_parquet(snakemake.input[0])
# the integrator settings the points were simulated with (schema defaults, then the config)
options = dict(snakemake.params.integrator)
closure, table = fit(spec, points, snakemake.wildcards.study,
                     metadata={"code": pipeline.code_digest(snakemake.input.code), "source_table": str(snakemake.input[0]),
                               "description": snakemake.params.spec.get("description", ""),
                               "options": options})
closure.save(snakemake.output.json)
pipeline.write_table(table, snakemake.output.predictions)
