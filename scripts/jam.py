"""The jam rule's command: one job of any study -> its packing file(s) below packings/.

    python scripts/jam.py JOB_JSON    (JOB_JSON: loosejam.archive.job_spec: spec, attrs,
                                       outputs)

Run by ``shell:``, not ``script:``: Snakemake reruns ``script:`` jobs whose script is
newer than their output, which in a fresh clone is every archived packing. Snakemake
sets NUMBA_NUM_THREADS (the job's threads) in the command, before numba is imported.
Progress lines go to stderr (the rule's log). The job's summary line goes to the log,
to stdout (Snakemake shows it on the terminal) and is appended to
<output_dir>/logs/progress.log, which `tail -f` follows on any executor.
The packing is computed in a child process and renamed into place whole
(loosejam.interrupt.write_job): Ctrl-C or TERM ends the job within a second with
one line in the log and exit status 130/143, leaving no file; a finished packing is
kept even when Snakemake is shutting down.
"""

import json
import sys
from pathlib import Path

job = json.loads(sys.argv[1])
first = Path(job["outputs"][0])  # <output_dir>/packings/<group>/<stem>.nc
try:  # a Ctrl-C during the imports is a KeyboardInterrupt; later ones are Interrupted
    from loosejam.interrupt import Interrupted, write_job

    progress_path = first.parents[2] / "logs" / "progress.log"
    progress_path.parent.mkdir(parents=True, exist_ok=True)
    with open(progress_path, "a") as progress:
        write_job(job, summary=(sys.stdout, sys.stderr, progress))
except KeyboardInterrupt:
    print(f"jam: interrupted by SIGINT: stopped, {first} not written", file=sys.stderr)
    sys.exit(130)
except Interrupted as exc:
    print(f"jam: {exc}: stopped, {first} not written", file=sys.stderr)
    sys.exit(exc.exit_status)
