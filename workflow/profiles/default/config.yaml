# The local profile: `snakemake --workflow-profile workflow/profiles/default` (the Makefile
# passes it). Every run writes its result atomically, so an interrupted pipeline resumes where
# it stopped: finished jobs are kept, the interrupted ones rerun.
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
keep-going: false
# Rerun a job when its inputs, params (the values it is given), code or software change;
# a change to one figure's sweep reruns only that figure's new points.
rerun-triggers: [mtime, params, input, software-env, code]
default-resources:
  mem_mb: 1000
  runtime: 30
