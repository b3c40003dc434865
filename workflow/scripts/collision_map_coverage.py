"""Share of the scenes' recorded collisions inside each collision map's domain (scene_coverage.csv)."""
import logging

import pandas as pd

from cohesive.collision_map import CollisionMap
from cohesive.scenes.common import Material
from cohesive.study import map_scenes, pipeline

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
material = Material.from_config(snakemake.params.material)
maps = {stem: CollisionMap.load(path) for stem, path in zip(snakemake.params.stems, i.maps)}
pair_csv = [i.pair] if isinstance(i.pair, str) else list(i.pair)  # [] without a pair scene
pair = pd.read_csv(pair_csv[0]) if pair_csv else None
collisions = map_scenes.scene_collisions(material, pair, map_scenes.runs_by_scene(i.json, i.npz))
table = map_scenes.coverage_table(maps, material, collisions)
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
