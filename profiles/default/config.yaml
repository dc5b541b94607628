# Workflow profile Snakemake picks up by itself (profiles/default): a local run on
# this project's 2-core machines. Override any key on the command line.
cores: 2                 # one jam job per core (each job is single-threaded)
keep-going: true         # a failed job does not stop the independent ones
rerun-incomplete: true   # after a kill, redo only the jobs that were cut off
printshellcmds: false
