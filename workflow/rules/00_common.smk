# Shared definitions for every rule file (included first: the glob is sorted).
from cohesive.study import snakefile as P

STUDIES = sorted(config["studies"])
CLOSURES = sorted(config.get("closures", {}))


def code(script):
    """Input ``code=`` of the rule running workflow/scripts/<script>: every library source file
    the script imports, directly or transitively (import graph, cohesive.study.codedeps).
    Snakemake does not track imported modules; as inputs, editing one reruns exactly the
    rules that run it (content checksums: a touch or a checkout restoring it reruns nothing).
    The Snakefile checks that every script rule declares it."""
    return P.code_inputs(ROOT / "workflow" / "scripts" / script)


INTEGRATOR = P.canonical(P.integrator_options(config))
# the collision map matching the studies' integrator options (docs/collision_map.md), shown
# beside the fitted closures as closure `map`; None without one
_CMAP_STEMS = [f"{m['dissipation']}_{m['break_point']}" for m in config.get("collision_map", {}).get("maps", [])]
_OWN_STEM = f"{INTEGRATOR.get('dissipation', 'consistent')}_{INTEGRATOR.get('break_point', 'pull-off')}"
CMAP_CLOSURE_STEM = _OWN_STEM if _OWN_STEM in _CMAP_STEMS else None
SIM_THREADS = int(config["simulation"].get("threads", 1))


wildcard_constraints:
    study="|".join(STUDIES) or "NO_STUDY",
    closure="|".join(CLOSURES) or "NO_CLOSURE",
    chunk=r"\d+",
