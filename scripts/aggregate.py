"""Snakemake script: combine the packings into results/phi_rcp.nc.

Unreadable packing files (truncated by a full disk, an interrupted copy) are removed
and named in one line on the terminal; the job then fails, so that the next run
recomputes exactly those packings.
"""

import sys

from loosejam.workflow.grid import UnreadablePackings, aggregate

try:
    with open(snakemake.log[0], "w") as log:  # noqa: F821
        sys.stderr = log
        aggregate(snakemake.params.config, list(snakemake.input),  # noqa: F821
                  snakemake.output[0])  # noqa: F821
except UnreadablePackings as exc:
    sys.stderr = sys.__stderr__
    sys.exit(f"aggregate: error: {exc}")
