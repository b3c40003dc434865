"""Parity plots of every closure of one study."""
import pandas as pd

from cohesive.study import pipeline
from cohesive.study.plotting import parity as figures
from cohesive.closures import Closure

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
for js, pred, png in zip(snakemake.input.json, snakemake.input.predictions, snakemake.output.png):
    figures.parity_plot(pd.read_parquet(pred), Closure.load(js), png)
