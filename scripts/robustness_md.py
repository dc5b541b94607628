"""The robustness_md rule's command: both damped-compression packings (paper_md_z6,
paper_md_knee) of one (R_r, X_s, seed) of the robustness study, from one compression.

    python scripts/robustness_md.py SPEC_JSON OUT_Z6 OUT_KNEE

SPEC_JSON as for scripts/robustness_jam.py; run by ``shell:`` for the same reason.
"""

import json
import sys

from loosejam.io import write_dataset
from loosejam.jamming import ProtocolSettings, jam_dataset
from loosejam.jamming.dynamic import jam_md_packings

spec = json.loads(sys.argv[1])
job = spec["job"]
settings = ProtocolSettings.from_mapping(spec["settings"])
results = jam_md_packings(job["Rr"], job["Xs"], job["seed"], job["n"], settings,
                          progress=sys.stderr)
for name, out in zip(("paper_md_z6", "paper_md_knee"), sys.argv[2:4], strict=True):
    write_dataset(jam_dataset(results[name]), out)
