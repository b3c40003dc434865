# SLURM runs:  snakemake --profile profiles/slurm [--configfile config/test.yaml]
# Needs snakemake-executor-plugin-slurm (pip) and a shared file system between
# the submit host and the nodes (the checkout, results/ and numba's cache).
# profiles/default is loaded too, as Snakemake's workflow profile, and wins per
# key: it sets cores: 2, rerun-incomplete and show-failed-logs (see there).
executor: slurm
# SLURM jobs in the queue at once (a grouped job counts once)
jobs: 100
# Outputs written on a node may show up late on the submit host's NFS view.
latency-wait: 60
# Under a remote executor `cores` does not limit the cluster as a whole (`jobs`
# does); it is the width of one grouped job: components that would need more
# CPUs than this run in series inside the job instead of asking for a bigger
# allocation.  profiles/default sets it to 2, the node of the local test
# cluster, and wins over this file: on a real cluster pass
# `--cores N --set-threads simulate_chunk=N` on the command line (N <= CPUs per node).
cores: 2
rerun-incomplete: true
show-failed-logs: true

default-resources:
  # per job, in MB and minutes (sbatch --mem, -t); SLURM kills a job over either.
  # Add slurm_account=... and slurm_partition=... here if your site needs them.
  mem_mb: 1000
  runtime: 20
set-resources:
  # a chunk job reads only its rows, one Parquet row group at a time: < 0.3 GB
  # peak whatever the design and chunk size (docs/scale-out.md); 10 min leaves room for slow nodes
  simulate_chunk:
    mem_mb: 2000
    runtime: 10
  # streams the chunks (one row group at a time): memory independent of the study size
  combine_chunks:
    mem_mb: 4000
    runtime: 30
  thresholds:
    mem_mb: 2000
    runtime: 30
  section6_grid:
    mem_mb: 2000
    runtime: 30

# Job grouping: many small Snakemake jobs become few SLURM jobs (each SLURM job
# costs a queue wait, a status-poll delay and one Snakemake start-up).
# Inside a grouped job the plugin's jobstep runs the members one after another
# (`--jobs 1`), each through srun; the job still asks for what its members would
# need side by side, up to `cores` CPUs (Snakemake's group resource layering).
groups:
  # what needs nothing else: the numba warm-up, each study's design, and the
  # Section 6 grid and its figures (they need only the warm-up), seconds each
  warm_numba: prep
  design: prep
  section6_grid: prep
  section6_figures: prep
  # the integrator trade-off and the extremes study need only the warm-up and a design
  tradeoff_integrator: prep
  tradeoff_extremes: prep
  # the simulations: independent chunks and each study's threshold bisection,
  # packed `group-components` at a time
  simulate_chunk: sim
  thresholds: sim
  # everything after the simulations is one connected component: tables,
  # fits, parity plots, the closure tables and the paper comparison
  combine_chunks: post
  fit_closure: post
  parity_plots: post
  closure_tables: post
  paper_comparison: post
  tradeoff_learning_curve: post
  # the collision map: built from the warm-up alone, but its validation and its
  # comparison with the fitted closures join it to the rest of `post`
  collision_map: post
  collision_map_validation: post
  collision_map_closures: post
  # the scenes (and their trade-off studies): one job for all of them, the engine's
  # warm-up first
  warm_scenes: scenes
  scene_pair: scenes
  scene_clouds_run: scenes
  scene_clouds_summary: scenes
  scene_channel_flow: scenes
  scene_channel_run: scenes
  scene_channel_summary: scenes
  tradeoff_scene_dt: scenes
  tradeoff_scene_providers: scenes
  scene_sensitivity_run: scenes
  scene_sensitivity: scenes
  # the map's agreement with the direct providers and its coverage of the scenes' collisions
  tradeoff_map_agreement: scenes
  collision_map_coverage: scenes
group-components:
  # all of it in one job
  prep: 100
  scenes: 1000
  # simulation jobs per SLURM job; they run in series, so the job's runtime
  # request is the sum of theirs (20 x 10 min, + 30 min where thresholds is in it):
  # keep it below the partition's MaxTime
  sim: 20
# Members of a group run one at a time, so a chunk gets the whole allocation:
# keep this equal to `cores`.  Per-point results do not depend on it (rows are
# independent; tests/test_slurm.py compares against a 1-thread local run).
set-threads:
  simulate_chunk: 2

# squeue, not sacct: sacct needs slurmdbd, which the local test cluster (and
# some sites) lack; squeue sees finished jobs for MinJobAge seconds (300 by
# default), and the plugin switches to sacct itself where MinJobAge is too short.
slurm-status-command: squeue
# first status check 10 s after a submission (plugin default 40 s); later
# checks back off by 10 s up to 180 s while nothing finishes
slurm-init-seconds-before-status-checks: 10
# SLURM's own stdout/stderr of each job, kept next to the rule logs
slurm-logdir: results/logs/slurm
slurm-keep-successful-logs: true
