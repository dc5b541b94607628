"""The robustness_md rule's command: both damped-compression packings (paper_md_z6,
paper_md_knee) of one (R_r, X_s, seed) of the robustness study, from one compression.

    python scripts/robustness_md.py JOB_JSON SETTINGS_JSON OUT_Z6 OUT_KNEE

The arguments as for scripts/robustness_jam.py; run by ``shell:`` for the same reason,
and computed in a child process as there (Ctrl-C or TERM: exit status 130/143, no file).
"""

import json
import sys

from loosejam.interrupt import Interrupted, mark_complete, run_in_child
from loosejam.io import follow_umask, write_dataset
from loosejam.jamming import ProtocolSettings, jam_dataset
from loosejam.jamming.dynamic import jam_md_packings

job = json.loads(sys.argv[1])
settings = ProtocolSettings.from_mapping(json.loads(sys.argv[2]))
try:
    results = run_in_child(jam_md_packings, job["Rr"], job["Xs"], job["seed"], job["n"],
                           settings, progress=sys.stderr)
except Interrupted as exc:
    print(f"robustness_md: {exc}: stopped, no file written", file=sys.stderr)
    sys.exit(exc.exit_status)
for name, out in zip(("paper_md_z6", "paper_md_knee"), sys.argv[3:5], strict=True):
    write_dataset(jam_dataset(results[name]), out)
    follow_umask(out)
for out in sys.argv[3:5]:
    mark_complete(out)
