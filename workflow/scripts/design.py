"""Design points of one study."""
import logging

from cohesive.study import pipeline
from cohesive.study.designs import Study

pipeline.setup_logging(snakemake.log[0])
st = Study.from_config(snakemake.wildcards.study, snakemake.params.study)
df = st.table()
logging.info("study %s: %d points (%s)", st.name, len(df), df["design"].value_counts().to_dict())
pipeline.write_table(df, snakemake.output[0])
