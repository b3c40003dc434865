# Local runs:  snakemake --profile profiles/default [--configfile config/test.yaml]
#
# Snakemake also loads this directory by itself, as the *workflow profile*,
# whenever it exists (profiles/default next to the Snakefile), including under
# `--profile profiles/slurm`, and a key set here then wins over the same key of
# the other profile.  So only keys that are right for every executor belong
# here: no executor, jobs, latency-wait, default-resources, set-resources or groups.
# `cores` is one of them on purpose: under the slurm executor it caps the CPUs of
# one grouped SLURM job (see profiles/slurm/config.yaml); override it with
# `--cores N` on the command line, which beats both profiles.
cores: 2
# a job killed half-way (Ctrl-C, node crash) is redone, not trusted
rerun-incomplete: true
# print a failed job's log: every rule logs to results/logs/...
show-failed-logs: true
# the greedy job selector: Snakemake's default ILP selector runs the CBC solver as a
# subprocess every time it picks jobs among more ready jobs than cores; for this workflow's
# many small, similar jobs that was ~1/3 of the main process's sampled CPU (py-spy during
# the clouds jobs); greedy packed the default pipeline's jobs as tightly (98 % of 2 cores
# busy; docs/pipeline.md, Performance)
scheduler: greedy
