"""Pair scene: table, agglomeration thresholds, Figs. 8-9, impact speeds, energy."""
from cohesive.study import pipeline
from cohesive.scenes import workflow
from cohesive.study.plotting import scenes as figures

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
out = snakemake.output
df, thr = workflow.run_pair_scene(cfg, out.table, out.thresholds, out.energy)
figures.fig8(df, thr, out.fig8)
figures.fig9(df, out.fig9)
tab, sticks = workflow.pair_impacts(cfg, df)
pipeline.write_table(tab, out.impacts)
pipeline.write_table(sticks, out.sticking)
figures.impact_figure(tab, sticks, out.impact_figure, "pair: normal impact speeds and impact parameters")
