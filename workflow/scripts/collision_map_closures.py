"""The collision map beside the fitted closures of one study: metrics rows of closure `map`
(on the same points each target's closures use) and its parity plot."""
import json

import pandas as pd

from cohesive.collision_map import CollisionMap
from cohesive.study import pipeline
from cohesive.study.collision_map import map_metrics, map_on_points
from cohesive.study.plotting.collision_map import map_parity_plot

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
study = snakemake.wildcards.study
points = pd.read_parquet(snakemake.input.points)
used = {}
for js, pred in zip(snakemake.input.json, snakemake.input.predictions):
    target = json.loads(open(js).read())["target"]
    p = pd.read_parquet(pred)
    ids = p.loc[p["used"], "point"].to_numpy()
    used[target] = sorted(set(used.get(target, [])) | set(ids.tolist()))
cm = CollisionMap.load(snakemake.input.map)
mapped = map_on_points(cm, points)
metrics = map_metrics(study, points, mapped, used)
pipeline.write_table(metrics, snakemake.output.metrics)
map_parity_plot(study, points, mapped, used, metrics, snakemake.output.png)
