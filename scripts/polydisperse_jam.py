"""Snakemake script: one packing of the polydisperse study -> its small netCDF."""

import sys

from loosejam.workflow_polydisperse import run_polydisperse_job

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    p = snakemake.params  # noqa: F821
    run_polydisperse_job(p.job["family"], p.job["delta"], p.job["seed"], p.n_particles,
                         p.placement, p.simulation, snakemake.output[0])  # noqa: F821
