"""Scene time step: collision counts and efficiency against dt."""
import logging

from cohesive.study import pipeline
from cohesive.study import tradeoffs_scenes as tradeoffs

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
table = tradeoffs.scene_dt_study(snakemake.params.cfg, snakemake.params.spec)
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
