"""Channel scene: particle-free spin-up and its analytic check."""
from cohesive.study import pipeline
from cohesive.scenes import workflow

pipeline.setup_logging(snakemake.log[0])
workflow.run_channel_flow(snakemake.params.cfg, snakemake.output.npz, snakemake.output.check)
