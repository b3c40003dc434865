"""Pair scene: table, agglomeration thresholds, Figs. 8-9."""
from cohesive.study import pipeline
from cohesive.scenes import workflow
from cohesive.study.plotting import scenes as figures

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
df, thr = workflow.run_pair_scene(cfg, snakemake.output.table, snakemake.output.thresholds)
figures.fig8(df, thr, snakemake.output.fig8)
figures.fig9(df, snakemake.output.fig9)
