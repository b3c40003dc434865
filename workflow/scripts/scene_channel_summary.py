"""Channel scene: efficiency table (95 % CIs over seeds), Fig. 14, impact speeds, energy."""
import numpy as np

from cohesive.study import pipeline
from cohesive.scenes import workflow
from cohesive.study.plotting import scenes as figures

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
out = snakemake.output
scene = workflow.channel_scene(cfg)
eff = workflow.efficiency_table(snakemake.input.json, e_m_first=False)
pipeline.write_table(eff, out.efficiency)
figures.fig14(eff, dict(np.load(snakemake.input.flow)), out.fig14, scene.t_end)
tab, sticks = workflow.write_scene_analysis(cfg, "channel", snakemake.input.json, snakemake.input.npz, out.impacts,
                                           out.sticking, out.energy)
figures.impact_figure(tab, sticks, out.impact_figure, "channel: normal impact speeds and impact parameters")
