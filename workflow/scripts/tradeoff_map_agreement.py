"""Map providers against their direct references, collision by collision, on the reference runs'
recorded collisions (map_agreement.csv)."""
import logging

import pandas as pd

from cohesive.scenes import workflow as SW
from cohesive.study import map_scenes, pipeline

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
cfg = snakemake.params.cfg
material = SW.material(cfg)
pairs = {scene: [tuple(p) for p in prs] for scene, prs in snakemake.params.pairs.items()}
providers = {n: SW.provider(cfg, n) for prs in pairs.values() for pr in prs for n in pr}
pair_csv = [i.pair] if isinstance(i.pair, str) else list(i.pair)  # [] without a pair scene
pair = pd.read_csv(pair_csv[0]) if pair_csv else None
collisions = map_scenes.scene_collisions(material, pair, map_scenes.runs_by_scene(i.json, i.npz))
table = map_scenes.agreement_table(providers, pairs, material, collisions)
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
