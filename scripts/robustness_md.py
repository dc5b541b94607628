"""Snakemake script: both damped-compression packings (paper_md_z6, paper_md_knee) of one
(R_r, X_s, seed) of the robustness study, from one compression."""

import os
import sys

os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821

from loosejam.io import write_dataset
from loosejam.jamming import ProtocolSettings, jam_dataset
from loosejam.jamming.dynamic import jam_md_packings

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    job = snakemake.params.job  # noqa: F821
    settings = ProtocolSettings.from_mapping(dict(snakemake.params.settings))  # noqa: F821
    results = jam_md_packings(job["Rr"], job["Xs"], job["seed"], job["n"], settings,
                              progress=log)
    for name, result in results.items():
        write_dataset(jam_dataset(result), getattr(snakemake.output, name))  # noqa: F821
