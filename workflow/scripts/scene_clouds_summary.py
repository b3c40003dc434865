"""Clouds scene: efficiency table (95 % CIs over seeds), Figs. 11-13."""
from cohesive.study import pipeline
from cohesive.scenes import workflow
from cohesive.study.plotting import scenes as figures

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
scene = workflow.clouds_scene(cfg)
eff = workflow.efficiency_table(snakemake.input.json)
pipeline.write_table(eff, snakemake.output.efficiency)
snaps, title = workflow.clouds_snapshots(cfg, snakemake.input.npz)
figures.fig11(snaps, title, snakemake.output.fig11)
figures.fig12(eff, snakemake.output.fig12, scene.t_efficiency)
figures.fig13(eff, snakemake.output.fig13, scene.n_first)
