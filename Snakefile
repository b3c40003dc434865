# cohesive: Pi designs -> soft-sphere runs -> closures -> parity plots -> the paper's Figs. 3-5.
#
#   snakemake -j2                                  # full reproduction (config/config.yaml)
#   snakemake -j2 --configfile config/test.yaml    # tiny, for tests and CI
#   snakemake --report results/report.html         # HTML report of every figure and table
#
# Every workflow/rules/*.smk is included (sorted), and each appends its final
# outputs to ALL_TARGETS, which `rule all` collects; later stages drop in their own .smk.
import os
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

min_version("8.0")

ROOT = Path(workflow.basedir)
SRC = ROOT / "src"
# the library in this checkout, for this process and for every script job it spawns
sys.path.insert(0, str(SRC))
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(SRC)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
)

# --configfile replaces the default instead of being deep-merged into it
if not workflow.config_settings.configfiles:

    configfile: str(ROOT / "config" / "config.yaml")


validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))

from cohesive.study import snakefile as _snakefile  # noqa: E402

_snakefile.check_config(config)

# Snakemake re-walks the ready jobs on a 1-s timer whose chains multiply with every finished job
# (hundreds of CPU seconds in the main process of the default pipeline): keep one pending
from cohesive.study import scheduling as _scheduling  # noqa: E402

_scheduling.coalesce_reevaluations()

ALL_TARGETS = []


rule all:
    default_target: True
    input:
        lambda wildcards: ALL_TARGETS,


for _smk in sorted((ROOT / "workflow" / "rules").glob("*.smk")):

    include: str(_smk)


# Every rule that runs a script declares the library code it imports as `input: code=code(...)`
# (workflow/rules/00_common.smk), for its own script: otherwise editing that code would not rerun it.
for _rule in workflow.rules:
    if _rule.script:
        _script = Path(_rule.script).name
        _declared = sorted(str(f) for f in getattr(_rule.input, "code", []))
        if _declared != sorted(code(_script)):
            raise WorkflowError(
                f"rule {_rule.name}: input code= must be code({_script!r}), the library files "
                f"its script imports (workflow/rules/00_common.smk)"
            )
