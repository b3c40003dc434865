"""Fit one closure to one study."""
import inspect

import pandas as pd

from cohesive.integrator import collide_batch

from cohesive.study import pipeline
from cohesive.closures import ClosureSpec
from cohesive.closures.fit import fit

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
spec = ClosureSpec.from_config(snakemake.wildcards.closure, snakemake.params.spec)
points = pd.read_parquet(snakemake.input[0])
# the integrator settings the points were simulated with (config over collide_batch's defaults)
defaults = {k: p.default for k, p in inspect.signature(collide_batch).parameters.items()
            if k in pipeline.INTEGRATOR_OPTIONS and p.default is not None}
options = {**defaults, **snakemake.params.integrator}
closure, table = fit(spec, points, snakemake.wildcards.study,
                     metadata={"code": pipeline.code_digest(snakemake.input.code), "source_table": str(snakemake.input[0]),
                               "description": snakemake.params.spec.get("description", ""),
                               "options": options})
closure.save(snakemake.output.json)
pipeline.write_table(table, snakemake.output.predictions)
