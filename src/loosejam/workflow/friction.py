"""The friction study (rules/friction.smk; docs/verdict.md): its jobs and its aggregate.

Configured in the config's ``friction`` section, all under the protocol ``friction``
(:mod:`loosejam.jamming.protocols.friction`), at one N:

* the mono curve: mono packings at every ``mono_mu`` with ``mono_seeds``;
* Delta: every point of ``points`` (mono first) at every ``delta_mu`` with
  ``delta_seeds``, paired by seed;
* the protocol variants: mono at ``variant_mu`` with ``mono_seeds``, each variant's
  settings over the study's (e.g. the compression rate halved).

A packing asked for twice (the mono curve and the Delta comparison share mono seeds)
is one job. File stems carry mu: ``n~<N>_Rr~<R_r>_Xs~<X_s>_mu~<mu>_seed~<seed>`` in the
group ``friction`` (a variant's group is ``friction-<label>``). The aggregate,
results/friction.nc, is :func:`loosejam.analysis.friction_study.write_friction`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .job import Job, packing_spec, simulation_knobs

PROTOCOL = "friction"
#: the folder of the study's packings (a variant's: ``friction-<label>``).
GROUP = "friction"


def stem(n_particles: int, size_ratio: float, x_small: float, mu: float, seed: int) -> str:
    """The file stem of one frictional packing (module docstring)."""
    return (f"n~{int(n_particles)}_Rr~{float(size_ratio)}_Xs~{float(x_small)}_"
            f"mu~{float(mu)}_seed~{int(seed)}")


def _job(sim: Mapping[str, Any], settings: Mapping[str, Any], group: str, n: int,
         point: tuple[float, float], mu: float, seed: int) -> Job:
    simulation = simulation_knobs(PROTOCOL, sim["law"], {**settings, "friction_mu": float(mu)})
    spec = packing_spec(simulation, n, point[0], point[1], seed)
    mono = point == (1.0, 0.0)
    return Job("friction", spec, (group,), stem(n, point[0], point[1], mu, seed),
               "mono" if mono else "binary")


def planned(config: Mapping[str, Any]) -> list[tuple[str, tuple[float, float], float, int]]:
    """(group, (R_r, X_s), mu, seed) of every packing of the study, without repeats,
    in the order: mono curve, Delta comparison, variants."""
    section = config[PROTOCOL]
    mono = (1.0, 0.0)
    rows = [(GROUP, mono, float(mu), int(seed))
            for mu in section["mono_mu"] for seed in section["mono_seeds"]]
    rows += [(GROUP, (float(p["size_ratio"]), float(p["x_small"])), float(mu), int(seed))
             for mu in section["delta_mu"] for p in section["points"]
             for seed in section["delta_seeds"]]
    rows += [(f"{GROUP}-{label}", mono, float(mu), int(seed))
             for label in section["variants"] for mu in section["variant_mu"]
             for seed in section["mono_seeds"]]
    return list(dict.fromkeys(rows))


def group_settings(config: Mapping[str, Any], group: str) -> dict[str, Any]:
    """The protocol settings of ``group``: the simulation's, the study's over them,
    and a variant's over those."""
    section = config[PROTOCOL]
    settings = {**config["simulation"]["protocol_settings"], **section["protocol_settings"]}
    if group != GROUP:
        settings.update(section["variants"][group[len(GROUP) + 1:]])
    return settings


def jobs(config: Mapping[str, Any]) -> list[Job]:
    """One job per packing of :func:`planned` for the validated config."""
    sim, n = config["simulation"], int(config[PROTOCOL]["n_particles"])
    return [_job(sim, group_settings(config, group), group, n, point, mu, seed)
            for group, point, mu, seed in planned(config)]
