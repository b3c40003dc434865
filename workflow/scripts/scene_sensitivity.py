"""Sensitivity study: results/scenes/sensitivity.csv from every variant's run file."""
import logging

from cohesive.study import pipeline, sensitivity

pipeline.setup_logging(snakemake.log[0])
table = sensitivity.sensitivity_table(snakemake.input.json)
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
