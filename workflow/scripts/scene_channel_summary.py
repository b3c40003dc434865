"""Channel scene: efficiency table (95 % CIs over seeds), Fig. 14, impact speeds, energy."""
import numpy as np

from cohesive.study import pipeline
from cohesive.scenes import figures, workflow

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
out = snakemake.output
scene = workflow.channel_scene(cfg)
eff = workflow.efficiency_table(snakemake.input.json, n_first_col=None)
pipeline.write_table(eff, out.efficiency)
figures.fig14(eff, dict(np.load(snakemake.input.flow)), out.fig14, scene.t_end)
workflow.write_scene_analysis(cfg, "channel", snakemake.input.json, snakemake.input.npz, out.impacts, out.sticking,
                              out.impact_figure, out.energy, out.coverage)
