"""Clouds scene: efficiency table (95 % CIs over seeds), Figs. 11-13, impact speeds, energy."""
from cohesive.study import pipeline
from cohesive.scenes import workflow
from cohesive.study.plotting import scenes as figures

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
out = snakemake.output
scene = workflow.clouds_scene(cfg)
eff = workflow.efficiency_table(snakemake.input.json)
pipeline.write_table(eff, out.efficiency)
snaps, title = workflow.clouds_snapshots(cfg, snakemake.input.npz)
figures.fig11(snaps, title, out.fig11)
figures.fig12(eff, out.fig12, scene.t_efficiency)
figures.fig13(eff, out.fig13, scene.n_first)
tab, sticks = workflow.write_scene_analysis(cfg, "clouds", snakemake.input.json, snakemake.input.npz, out.impacts,
                                           out.sticking, out.energy)
figures.impact_figure(tab, sticks, out.impact_figure, "clouds: normal impact speeds and impact parameters")
