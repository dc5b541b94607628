"""Snakemake script: jam one (R_r, X_s, seed) packing -> results/packings/...nc.

Progress lines go to the rule's log. The packing's one summary line goes to the log,
to stdout (Snakemake shows it on the terminal) and is appended to
<output_dir>/logs/progress.log, which `tail -f` follows on any executor.
"""

import os
import sys
from pathlib import Path

# Snakemake gives parallelism across jobs: numba gets exactly the job's threads.
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821

from loosejam.workflow import run_jam_job

log_path = Path(snakemake.log[0])  # noqa: F821  <output_dir>/logs/jam/<point>.log
with open(log_path, "w") as log, open(log_path.parents[1] / "progress.log", "a") as progress:
    sys.stderr = log
    point = snakemake.params.point  # noqa: F821
    run_jam_job(
        float(point["Rr"]), float(point["Xs"]), int(point["seed"]),
        snakemake.params.simulation, snakemake.params.save_positions,  # noqa: F821
        snakemake.output[0], summary=(sys.stdout, log, progress),  # noqa: F821
    )
