"""The robustness study (rules/robustness.smk; docs/verdict.md): its jobs.

Delta of a few near-mono points under each protocol, from the same seeds, configured
in the config's ``robustness`` section. ``paper_md_z6`` and ``paper_md_knee`` come
from ONE damped compression: one ``paper_md`` job gives both files. The aggregate is
``loosejam.analysis.robustness.write_robustness``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .job import MD_OUTPUTS, Job, binary_job, simulation_knobs


def jobs(config: Mapping[str, Any]) -> list[Job]:
    """One job per (point, protocol, seed) of the validated config (one per md pair).

    Protocol settings: the simulation's, with the study's ``protocol_settings`` over
    them; each job keeps only the knobs its protocol reads.
    """
    section, sim = config["robustness"], config["simulation"]
    settings = {**sim["protocol_settings"], **section["protocol_settings"]}
    protocols = []
    for protocol in section["protocols"]:
        name = "paper_md" if protocol in MD_OUTPUTS else protocol
        if name not in protocols:
            protocols.append(name)
    out = []
    for p in section["points"]:
        for protocol in protocols:
            simulation = simulation_knobs(protocol, sim["law"], settings)
            out += [binary_job("robustness", simulation, int(section["n_particles"]),
                               p["size_ratio"], p["x_small"], seed)
                    for seed in section["seeds"]]
    return out
