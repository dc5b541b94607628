"""Snakemake script: one packing of the robustness study (extrapolate, bisect, paper_z6)."""

import os
import sys

os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821

from loosejam.io import write_dataset
from loosejam.jamming import ProtocolSettings, jam_dataset, jam_packing

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    job = snakemake.params.job  # noqa: F821
    settings = ProtocolSettings.from_mapping(dict(snakemake.params.settings))  # noqa: F821
    result = jam_packing(job["Rr"], job["Xs"], job["seed"], job["n"], settings, progress=log)
    write_dataset(jam_dataset(result), snakemake.output[0])  # noqa: F821
