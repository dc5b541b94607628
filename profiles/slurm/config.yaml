# SLURM profile: snakemake --workflow-profile profiles/slurm
# Needs the official executor plugin, snakemake-executor-plugin-slurm (the `slurm`
# extra: pip install -e '.[slurm]'; requirements.lock pins it). Tested against a
# single-node Slurm 22.05 by tests/slurm/test_slurm.py; docs/pipeline.md ("On a SLURM
# cluster") says how the sizes were found.
# SITE VALUES: the two lines marked SITE are yours to fill in; nothing else is site-specific.
executor: slurm          # submit every job with sbatch, poll its state with sacct
jobs: 50                 # submissions queued or running at once
latency-wait: 60         # seconds to wait for an output: shared file systems show new files late
keep-going: true         # a failed job does not stop the independent ones
rerun-incomplete: true   # after a kill, redo only the jobs that were cut off
# With a remote executor, cores caps the CPUs of one group job: the 20 jam jobs of a
# submission run one after another on one CPU instead of asking for 20 CPUs at once.
cores: 1
default-resources:               # every rule's, unless set-resources says otherwise
  slurm_account: "CHANGE_ME"     # SITE: your account (sacctmgr show assoc user=$USER)
  slurm_partition: "CHANGE_ME"   # SITE: a partition for serial jobs of up to ~2 h
  runtime: 15                    # minutes; theory and figures take well under one
  mem_mb: 1000                   # MB; ample for theory and figures
  cpus_per_task: 1               # every rule is single-threaded (threads: 1)
set-resources:           # per rule, sized from the benchmark files (docs/pipeline.md, "Sizing")
  jam:                   # one packing. N = 5000: 31-99 CPU s, 259-295 MB peak
    runtime: 5           # minutes: 3x the slowest packing measured; scale with N
    mem_mb: 1000         # 3.4x the measured peak
  aggregate:             # reads every packing once (205 files at the default grid)
    runtime: 10          # minutes
    mem_mb: 2000         # MB; it opens every packing, Figure 2's with positions
# Group jam jobs: 20 per submission (a group job's runtime is the sum, 20 x 5 min),
# so ~11 submissions of ~30 min replace 205 queue waits for jobs of 1.5 min.
groups:                  # rule: group
  jam: jam_batch         # every jam job joins the group jam_batch
group-components:        # group: how many of its jobs go in one submission
  jam_batch: 20          # jam jobs (independent DAG components) per submission
