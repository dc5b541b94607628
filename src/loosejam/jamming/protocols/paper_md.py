"""``paper_md_z6`` and ``paper_md_knee``: the paper's rule as a DEM runs it.

A damped uniaxial compression at a constant strain rate
(:func:`loosejam.jamming.dynamic.compress`), probed by relaxed copies, stopped where the
relaxed Z over all particles reaches ``paper_z_target`` (6; ``paper_md_z6``) or at the
knee of Z(phi) (``paper_md_knee``). ONE compression gives both values
(:func:`md_outcomes`; :func:`loosejam.jamming.job.jam_md_packings` writes both
packings from it); both protocols share the settings record :class:`PaperMDSettings`.
The physics and the stopping rules are described in :mod:`loosejam.jamming.dynamic`.
Units: d_l, eps, m = 1, t0 = sqrt(m d_l^2 / eps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...dem import MinimiseResult, State, evaluate
from ..dynamic import CompressionTrace, Relaxation, compress
from .driver import DEFAULTS, Driver, DriverSettings, Outcome, ProtocolSpec, register_protocol

#: the damped-dynamics protocols (one compression gives both stopping values).
MD_PROTOCOLS = ("paper_md_z6", "paper_md_knee")


@dataclass(frozen=True)
class PaperMDSettings(DriverSettings):
    """The knobs of ``paper_md_z6`` and ``paper_md_knee``: DriverSettings' plus
    ``paper_z_target`` and the damped compression's ``md_strain_rate`` (1/t0), ``md_dt``
    (t0), ``md_gamma`` (m/t0), ``md_chunk_strain``, ``md_sample_dphi``, ``md_probe_z``,
    ``md_probe_every``, ``md_relax_force_tol``, ``md_relax_max_steps``, ``md_h_min``,
    ``md_knee_fraction``, ``md_phi_max`` (see :func:`loosejam.jamming.dynamic.compress`).
    Defaults and ranges: the config schema. Raises ValueError as DriverSettings.
    """

    protocol: str = "paper_md_z6"
    paper_z_target: float = DEFAULTS["paper_z_target"]
    md_strain_rate: float = DEFAULTS["md_strain_rate"]
    md_dt: float = DEFAULTS["md_dt"]
    md_gamma: float = DEFAULTS["md_gamma"]
    md_chunk_strain: float = DEFAULTS["md_chunk_strain"]
    md_sample_dphi: float = DEFAULTS["md_sample_dphi"]
    md_probe_z: float = DEFAULTS["md_probe_z"]
    md_probe_every: int = DEFAULTS["md_probe_every"]
    md_relax_force_tol: float = DEFAULTS["md_relax_force_tol"]
    md_relax_max_steps: int = DEFAULTS["md_relax_max_steps"]
    md_h_min: float = DEFAULTS["md_h_min"]
    md_knee_fraction: float = DEFAULTS["md_knee_fraction"]
    md_phi_max: float = DEFAULTS["md_phi_max"]


def fire_relaxer(driver: Driver, max_steps: int):
    """A probe relaxer that minimises with FIRE through ``driver`` (whose force_tol and
    energy_tol apply) for at most ``max_steps`` iterations: "unjammed" when the energy
    per particle ends below energy_tol, "balanced" when FIRE converged on forces, else
    "max_steps"; its ``steps`` are the FIRE iterations (force evaluations), which the
    trace counts. The cap keeps probes near phi_J affordable (critical slowing down);
    the contact threshold ``md_h_min`` is what makes the count of a capped probe
    meaningful. Raises BudgetExceeded past the driver's budget.
    """
    settings = driver.settings.with_(max_steps=int(max_steps))

    def run(state: State) -> Relaxation:
        state.velocities = None
        old, driver.settings = driver.settings, settings
        try:
            result = driver.minimise(state)
        finally:
            driver.settings = old
        if not driver.jammed(result):
            reason = "unjammed"
        else:
            reason = "balanced" if result.converged else "max_steps"
        return Relaxation(state, result.pressure, result.energy, result.steps, reason)

    return run


def _final(state: State, law: str, steps: int, force_evaluations: int) -> MinimiseResult:
    # the probe's state as a minimisation result (its pressure and overlaps are reported)
    ev = evaluate(state.positions, state.diameters, state.box, law)
    return MinimiseResult(
        energy=ev.energy, energy_per_particle=ev.energy / state.n, pressure=ev.pressure,
        stress=ev.stress,
        max_force=float(np.max(np.linalg.norm(ev.forces, axis=1))) if state.n else 0.0,
        mean_contact_force=ev.mean_contact_force, n_contacts=ev.n_contacts, steps=steps,
        force_evaluations=force_evaluations, n_rebuilds=0, converged=True, reason="relaxed",
    )


def md_outcomes(driver: Driver, state: State) -> dict[str, Outcome]:
    """Both damped-compression stops of one packing: {"paper_md_z6": Outcome,
    "paper_md_knee": Outcome}, from ONE compression of the minimised start ``state``.

    ``driver.settings``: a PaperMDSettings. Each Outcome's state is the relaxed probe
    at the first sample at or above its stop (its pressure and overlaps are the ones
    reported), phi_j_err half the sample spacing, and ``trace`` the whole compression
    as (phi, Z naive, Z relaxed) rows. The dynamics steps are added to
    ``driver.force_evaluations``. A stop that was not reached has status
    "not converged" and NaN phi_J. ``driver.md_trace`` keeps the CompressionTrace
    (for the knee's sensitivity and the naive stops). Raises ValueError as
    :func:`loosejam.jamming.dynamic.compress`, BudgetExceeded past the budget.
    """
    s = driver.settings
    probes = Driver(s.with_(force_tol=s.md_relax_force_tol), progress=None)
    trace: CompressionTrace = compress(
        state, s, progress=driver.progress,
        relaxer=fire_relaxer(probes, s.md_relax_max_steps))
    driver.force_evaluations += trace.force_evaluations  # probe iterations included
    driver.minimisations += probes.minimisations
    driver.md_trace = trace
    rows = [(smp.phi, smp.z_naive, smp.z_relaxed) for smp in trace.samples]
    outcomes = {}
    for name, phi in (("paper_md_z6", trace.z6()), ("paper_md_knee", trace.knee())):
        if not math.isfinite(phi):
            outcomes[name] = Outcome(math.nan, math.nan, state, None, "not converged",
                                     f"{name}: stop not reached by phi={state.phi:.5f}",
                                     trace=rows)
            continue
        k = trace.sample_at(phi)
        probe = trace.probes[k]
        smp = trace.samples[k]
        outcomes[name] = Outcome(
            phi, 0.5 * s.md_sample_dphi, probe,
            _final(probe, s.law, smp.relax_steps, trace.force_evaluations),
            reason="" if smp.relax_reason != "max_steps" else "probe hit md_relax_max_steps",
            trace=rows,
        )
    return outcomes


def _stop(name: str):
    def run(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
        return md_outcomes(driver, state)[name]

    run.__doc__ = f"The protocol {name}: the {name} Outcome of :func:`md_outcomes`."
    return run


register_protocol(ProtocolSpec(name="paper_md_z6", settings=PaperMDSettings,
                               run=_stop("paper_md_z6")))
register_protocol(ProtocolSpec(name="paper_md_knee", settings=PaperMDSettings,
                               run=_stop("paper_md_knee")))
