"""Channel scene: efficiency table (95 % CIs over seeds), Fig. 14."""
import numpy as np

from cohesive.study import pipeline
from cohesive.scenes import workflow
from cohesive.study.plotting import scenes as figures

pipeline.setup_logging(snakemake.log[0])
cfg = snakemake.params.cfg
scene = workflow.channel_scene(cfg)
eff = workflow.efficiency_table(snakemake.input.json, e_m_first=False)
pipeline.write_table(eff, snakemake.output.efficiency)
figures.fig14(eff, dict(np.load(snakemake.input.flow)), snakemake.output.fig14, scene.t_end)
