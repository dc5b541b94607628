"""Snakemake script: one start of the accuracy study, every level -> results/accuracy/...

Computed in a child process (loosejam.interrupt.run_in_child): Ctrl-C or TERM ends
the job within a second, exit status 130/143, and no (partial) file is left.
"""

import os
import sys

# Snakemake gives parallelism across jobs: numba gets exactly the job's threads.
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821

from loosejam.interrupt import Interrupted, mark_complete, remove_partial, run_in_child
from loosejam.io import rule_script
from loosejam.workflow import run_accuracy_job

with rule_script(snakemake):  # noqa: F821
    params, out = snakemake.params, snakemake.output[0]  # noqa: F821
    try:
        run_in_child(run_accuracy_job, params.method, params.base, params.job, out)
    except Interrupted as exc:
        remove_partial(out)
        print(f"accuracy_jam: {exc}: stopped, {out} not written", file=sys.stderr)
        sys.exit(exc.exit_status)
    mark_complete(out)
