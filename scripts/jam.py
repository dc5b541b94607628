"""The jam rule's command: jam one (R_r, X_s, seed) packing -> results/packings/...nc.

    python scripts/jam.py JOB_JSON OUT    (JOB_JSON: loosejam.archive.job_spec)

Run by ``shell:``, not ``script:``: Snakemake reruns ``script:`` jobs whose script is
newer than their output, which in a fresh clone is every archived packing. Snakemake
sets NUMBA_NUM_THREADS (the job's threads) in the command, before numba is imported.
"""

import json
import sys

from loosejam.workflow import run_jam_job

job = json.loads(sys.argv[1])
run_jam_job(job["size_ratio"], job["x_small"], job["seed"], job["simulation"],
            job["save_positions"], sys.argv[2], attrs=job["attrs"])
