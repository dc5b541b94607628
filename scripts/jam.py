"""The jam rule's command: jam one (R_r, X_s, seed) packing -> results/packings/...nc.

    python scripts/jam.py JOB_JSON OUT    (JOB_JSON: loosejam.archive.job_spec)

Run by ``shell:``, not ``script:``: Snakemake reruns ``script:`` jobs whose script is
newer than their output, which in a fresh clone is every archived packing. Snakemake
sets NUMBA_NUM_THREADS (the job's threads) in the command, before numba is imported.
Progress lines go to stderr (the rule's log). The packing's one summary line goes to
the log, to stdout (Snakemake shows it on the terminal) and is appended to
<output_dir>/logs/progress.log, which `tail -f` follows on any executor.
The packing is computed in a child process and renamed into place whole
(loosejam.interrupt.write_packing): Ctrl-C or TERM ends the job within a second with
one line in the log and exit status 130/143, leaving no file; a finished packing is
kept even when Snakemake is shutting down.
"""

import json
import sys
from pathlib import Path

job, out = json.loads(sys.argv[1]), Path(sys.argv[2])  # out: <output_dir>/packings/<stem>.nc
try:  # a Ctrl-C during the imports is a KeyboardInterrupt; later ones are Interrupted
    from loosejam.interrupt import Interrupted, write_packing
    from loosejam.workflow import run_jam_job

    progress_path = out.parents[1] / "logs" / "progress.log"
    progress_path.parent.mkdir(parents=True, exist_ok=True)
    with open(progress_path, "a") as progress:
        write_packing(out, run_jam_job, size_ratio=job["size_ratio"], x_small=job["x_small"],
                      seed=job["seed"], simulation=job["simulation"],
                      save_positions=job["save_positions"], attrs=job["attrs"],
                      summary=(sys.stdout, sys.stderr, progress))
except KeyboardInterrupt:
    print(f"jam: interrupted by SIGINT: stopped, {out} not written", file=sys.stderr)
    sys.exit(130)
except Interrupted as exc:
    print(f"jam: {exc}: stopped, {out} not written", file=sys.stderr)
    sys.exit(exc.exit_status)
