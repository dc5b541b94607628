"""The robustness_jam rule's command: one packing of the robustness study (extrapolate,
bisect, paper_z6) -> results/robustness/<protocol>/...nc.

    python scripts/robustness_jam.py JOB_JSON SETTINGS_JSON OUT

JOB_JSON: {"n", "Rr", "Xs", "seed"}; SETTINGS_JSON: the protocol, law and knobs
(``loosejam.jamming.settings_for``; rules/robustness.smk).
Run by ``shell:``, not ``script:``: Snakemake reruns a ``script:`` job whose script is
newer than its output, which in a fresh clone is every committed packing (as for
scripts/jam.py). Snakemake sets NUMBA_NUM_THREADS in the command, before numba is
imported. Progress lines go to stderr (the rule's log).
"""

import json
import sys

from loosejam.io import write_dataset
from loosejam.jamming import jam_dataset, jam_packing, settings_for

job = json.loads(sys.argv[1])
settings = settings_for(json.loads(sys.argv[2]))
result = jam_packing(job["Rr"], job["Xs"], job["seed"], job["n"], settings,
                     progress=sys.stderr)
write_dataset(jam_dataset(result), sys.argv[3])
