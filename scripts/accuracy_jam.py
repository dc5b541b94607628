"""Snakemake script: one start of the accuracy study, every level -> results/accuracy/..."""

import os
import sys

# Snakemake gives parallelism across jobs: numba gets exactly the job's threads.
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821

from loosejam.workflow import run_accuracy_job

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    params = snakemake.params  # noqa: F821
    run_accuracy_job(params.method, params.base, params.job, snakemake.output[0])  # noqa: F821
