"""validation.csv (every map) and errors.png/.pdf/.csv (the first map) with each study's box."""
import logging

import pandas as pd

from cohesive.collision_map import CollisionMap
from cohesive.study import pipeline
from cohesive.study.collision_map import coverage, error_grid, study_boxes
from cohesive.study.plotting.collision_map import error_figure

pipeline.setup_logging(snakemake.log[0])
tables = []
for stem, path in zip(snakemake.params.stems, snakemake.input.tables):
    t = pd.read_csv(path)
    t.insert(0, "map", stem)
    tables.append(t)
pipeline.write_table(pd.concat(tables, ignore_index=True), snakemake.output.table)
cm = CollisionMap.load(snakemake.input.maps[0])
boxes = study_boxes(snakemake.params.boxes)
logging.getLogger(__name__).info("study boxes in the domain:\n%s", coverage(cm, boxes).to_string())
grid = error_grid(pd.read_parquet(snakemake.input.points[0]))
pipeline.write_table(grid, snakemake.output.data)
error_figure(cm, grid, boxes, snakemake.output.png)  # and snakemake.output.pdf, same stem
