# The cluster profile: `snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml`
# (needs the `cluster` extra: snakemake-executor-plugin-slurm). Every run point is its own SLURM
# job; jobs share nothing but their files (the repository's results/ on a shared filesystem).
# Set your account and partition here or on the command line, e.g.
#   --default-resources slurm_account=myproj slurm_partition=short
executor: slurm
jobs: 200
latency-wait: 60
retries: 1
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
rerun-triggers: [mtime, params, input, software-env, code]
default-resources:
  # slurm_account: myproj
  # slurm_partition: short
  cpus_per_task: 1
  mem_mb: 1000
  runtime: 15
# Short jobs submitted together: a group job is one SLURM allocation that runs its jobs (their
# resources summed where they run side by side, runtimes summed where in series), so the queue
# and each job's start-up are paid once per group. Groups take effect on cluster executors only
# (a local run ignores them); the calibrated event points, 20 a group, and the studies' event
# points (rule simulate_study: the boundaries' grid, the optimal team's team sizes), 20 a group.
groups:
  - calibration_run=calibrated_points
  - simulate_study=study_points
group-components:
  - calibrated_points=20
  - study_points=20
# Per-rule resources (minutes, MiB): generous bounds for the paper profile (docs/pipeline.md has
# the measured costs: the largest event job, 3 runs of 5000 x 420 s in the big arena, takes a
# few CPU-minutes; one sensor replica at the paper profile's 10000 s cap, seconds; a study's
# event point, at most 4 s).
set-resources:
  simulate_event:
    runtime: 30
    mem_mb: 2000
  simulate_study:
    runtime: 5
  simulate_sensor:
    runtime: 30
    mem_mb: 2000
  analytic:
    runtime: 15
    mem_mb: 2000
  table:
    runtime: 20
    mem_mb: 4000
  compare:
    runtime: 10
    mem_mb: 2000
  fig4:
    runtime: 5
  fig5:
    runtime: 5
  fig6:
    runtime: 5
  fig7:
    runtime: 5
  fig8:
    runtime: 5
