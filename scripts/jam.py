"""The jam rule's command: one job of any study -> its packing file(s) below packings/.

    python scripts/jam.py JOB_JSON    (JOB_JSON: loosejam.archive.job_spec: spec, attrs,
                                       outputs)

Run by ``shell:``, not ``script:``: Snakemake reruns ``script:`` jobs whose script is
newer than their output, which in a fresh clone is every archived packing. Snakemake
sets NUMBA_NUM_THREADS (the job's threads) in the command, before numba is imported.
Progress lines go to stderr (the rule's log). The job's summary line goes to the log,
to stdout (Snakemake shows it on the terminal) and is appended to
<output_dir>/logs/progress.log, which `tail -f` follows on any executor.
"""

import json
import sys
from pathlib import Path

from loosejam.workflow.job import run_job

job = json.loads(sys.argv[1])
outputs = [Path(p) for p in job["outputs"]]  # <output_dir>/packings/<group>/<stem>.nc
progress_path = outputs[0].parents[2] / "logs" / "progress.log"
progress_path.parent.mkdir(parents=True, exist_ok=True)
with open(progress_path, "a") as progress:
    run_job(job["spec"], outputs, attrs=job["attrs"], summary=(sys.stdout, sys.stderr, progress))
