"""Snakemake script: jam one (R_r, X_s, seed) packing -> results/packings/...nc."""

import os
import sys

# Snakemake gives parallelism across jobs: numba gets exactly the job's threads.
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821

from loosejam.workflow import run_jam_job

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    point = snakemake.params.point  # noqa: F821
    run_jam_job(
        float(point["Rr"]), float(point["Xs"]), int(point["seed"]),
        snakemake.params.simulation, snakemake.params.save_positions,  # noqa: F821
        snakemake.output[0], attrs=snakemake.params.archive,  # noqa: F821
    )
