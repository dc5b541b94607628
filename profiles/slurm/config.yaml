# SLURM profile: snakemake --workflow-profile profiles/slurm
# Needs the executor plugin: pip install snakemake-executor-plugin-slurm
# SITE VALUES: the two lines marked SITE are yours to fill in; nothing else is site-specific.
executor: slurm
jobs: 50                  # submissions in flight at once
latency-wait: 60          # shared file systems are slow to show new files
keep-going: true
rerun-incomplete: true
default-resources:
  slurm_account: "CHANGE_ME"     # SITE: your account (sacctmgr show assoc user=$USER)
  slurm_partition: "CHANGE_ME"   # SITE: a partition for short serial jobs
  runtime: 15                    # minutes
  mem_mb: 1000
  cpus_per_task: 1
set-resources:
  jam:                     # one N = 5000 packing: ~1.5 CPU minutes measured; N = 20 000: ~8
    runtime: 20
    mem_mb: 1000
  aggregate:
    runtime: 10
    mem_mb: 2000
# Many short jam jobs go out as one submission each of 20 jobs, run one after another.
groups:
  jam: jam_batch
group-components:
  jam_batch: 20
