"""Snakemake script: one packing of the polydisperse study -> its small netCDF.

Computed in a child process (loosejam.interrupt.run_in_child): Ctrl-C or TERM ends
the job within a second, exit status 130/143, and no (partial) file is left.
"""

import sys

from loosejam.interrupt import Interrupted, mark_complete, remove_partial, run_in_child
from loosejam.io import rule_script
from loosejam.workflow_polydisperse import run_polydisperse_job

with rule_script(snakemake):  # noqa: F821
    p, out = snakemake.params, snakemake.output[0]  # noqa: F821
    try:
        run_in_child(run_polydisperse_job, p.job["family"], p.job["delta"], p.job["seed"],
                     p.n_particles, p.placement, p.simulation, out)
    except Interrupted as exc:
        remove_partial(out)
        print(f"polydisperse_jam: {exc}: stopped, {out} not written", file=sys.stderr)
        sys.exit(exc.exit_status)
    mark_complete(out)
