"""The paper's Figs. 3-5, PNG and CSV each."""
import pandas as pd

from cohesive.study import pipeline
from cohesive.study.plotting import section6 as figures

pipeline.setup_logging(snakemake.log[0])
grid = pd.read_parquet(snakemake.input[0])
for fig, png, csv in zip(snakemake.params.figs, snakemake.output.png, snakemake.output.csv):
    figures.section6_figure(grid, fig, png, csv)
