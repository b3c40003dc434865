"""Build and validate one collision map (results/collision_map/<stem>.npz)."""
from cohesive.study import pipeline
from cohesive.study.collision_map import build_and_validate, spec_from_config

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
dissipation, break_point = snakemake.wildcards.stem.split("_", 1)
block = snakemake.params.spec
cm, points, table = build_and_validate(spec_from_config(block, dissipation, break_point), block["validation"])
cm.save(snakemake.output.map)
pipeline.write_table(points, snakemake.output.points)
pipeline.write_table(table, snakemake.output.table)
