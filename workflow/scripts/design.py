"""Design points of one study (Parquet row groups of chunks.ROW_GROUP_ROWS: chunk jobs read only theirs)."""
import logging

from cohesive.study import chunks, pipeline
from cohesive.study.designs import Study

pipeline.setup_logging(snakemake.log[0])
st = Study.from_config(snakemake.wildcards.study, snakemake.params.study)
df = st.table()
logging.info("study %s: %d points (%s)", st.name, len(df), df["design"].value_counts().to_dict())
chunks.write_design(df, snakemake.output[0])
