# Shared definitions for every rule file (included first: the glob is sorted).
from cohesive.study import pipeline as P

STUDIES = sorted(config["studies"])
CLOSURES = sorted(config.get("closures", {}))
# content hashes of the library code each stage runs: editing it reruns that stage
# (declared as params, because Snakemake does not track imported modules)
SIM_HASH = P.code_hash(SRC / "cohesive")
FIT_HASH = P.code_hash(SRC / "cohesive", ("closures/*.py", "study/designs.py", "physics/groups.py"))
FIG_HASH = P.code_hash(SRC / "cohesive", ("study/figures.py", "closures/*.py"))
INTEGRATOR = P.canonical(P.integrator_options(config))
SIM_THREADS = int(config["simulation"].get("threads", 1))


wildcard_constraints:
    study="|".join(STUDIES) or "NO_STUDY",
    closure="|".join(CLOSURES) or "NO_CLOSURE",
    chunk=r"\d+",
