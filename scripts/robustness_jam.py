"""The robustness_jam rule's command: one packing of the robustness study (extrapolate,
bisect, paper_z6) -> results/robustness/<protocol>/...nc.

    python scripts/robustness_jam.py JOB_JSON SETTINGS_JSON OUT

JOB_JSON: {"n", "Rr", "Xs", "seed"}; SETTINGS_JSON: the ProtocolSettings fields
(rules/robustness.smk).
Run by ``shell:``, not ``script:``: Snakemake reruns a ``script:`` job whose script is
newer than its output, which in a fresh clone is every committed packing (as for
scripts/jam.py). Snakemake sets NUMBA_NUM_THREADS in the command, before numba is
imported. Progress lines go to stderr (the rule's log). The packing is computed in a
child process (loosejam.interrupt.run_in_child): Ctrl-C or TERM ends the job within a
second, exit status 130/143, no file.
"""

import json
import sys

from loosejam.interrupt import Interrupted, mark_complete, run_in_child
from loosejam.io import follow_umask, write_dataset
from loosejam.jamming import ProtocolSettings, jam_dataset, jam_packing

job = json.loads(sys.argv[1])
settings = ProtocolSettings.from_mapping(json.loads(sys.argv[2]))
try:
    result = run_in_child(jam_packing, job["Rr"], job["Xs"], job["seed"], job["n"], settings,
                          progress=sys.stderr)
except Interrupted as exc:
    print(f"robustness_jam: {exc}: stopped, {sys.argv[3]} not written", file=sys.stderr)
    sys.exit(exc.exit_status)
write_dataset(jam_dataset(result), sys.argv[3])
follow_umask(sys.argv[3])
mark_complete(sys.argv[3])
