"""The robustness_md rule's command: both damped-compression packings (paper_md_z6,
paper_md_knee) of one (R_r, X_s, seed) of the robustness study, from one compression.

    python scripts/robustness_md.py JOB_JSON SETTINGS_JSON OUT_Z6 OUT_KNEE

The arguments as for scripts/robustness_jam.py; run by ``shell:`` for the same reason.
"""

import json
import sys

from loosejam.io import write_dataset
from loosejam.jamming import jam_dataset, jam_md_packings, settings_for

job = json.loads(sys.argv[1])
settings = settings_for({**json.loads(sys.argv[2]), "protocol": "paper_md_z6"})
results = jam_md_packings(job["Rr"], job["Xs"], job["seed"], job["n"], settings,
                          progress=sys.stderr)
for name, out in zip(("paper_md_z6", "paper_md_knee"), sys.argv[3:5], strict=True):
    write_dataset(jam_dataset(results[name]), out)
