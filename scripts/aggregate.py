"""Snakemake script: combine the packings into results/phi_rcp.nc.

Unreadable packing files (truncated by a full disk, an interrupted copy) are removed
and named in one line, in the log and on the terminal; the job then fails, so that
the next run recomputes exactly those packings (loosejam.workflow.aggregate reads
them itself: check=() skips the generic check of rule_script).
"""

from loosejam.io import rule_script
from loosejam.workflow.grid import UnreadablePackings, aggregate

with rule_script(snakemake, check=()) as log:  # noqa: F821
    try:
        aggregate(snakemake.params.config, list(snakemake.input),  # noqa: F821
                  snakemake.output[0])  # noqa: F821
    except UnreadablePackings as exc:
        print(f"aggregate: error: {exc}", file=log, flush=True)
        raise SystemExit(f"aggregate: error: {exc}") from None
