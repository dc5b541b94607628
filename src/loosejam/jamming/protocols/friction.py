"""``friction``: phi_J of frictional spheres, a damped compression then a pressure ladder.

The protocol (docs/jamming.md, "The frictional protocol", states it with its measured
parameter effects):

1. **Start.** The common minimised random start (at ``phi_start``) is shrunk to
   ``friction_phi_start`` (0.50: below phi_c(mu = 10) ~ 0.544, Silbert 2010), at rest.
2. **Damped compression.** All diameters grow as d(t) = d(0) exp(``friction_rate`` t)
   under damped dynamics with friction (velocity Verlet for v and w, the rigid-body
   kernel; viscous damping ``friction_gamma`` on v and w; time step ``friction_dt``).
   Every ``friction_probe_dphi`` of phi a copy is *relaxed* (below) at fixed size; the
   compression itself goes on from the moving state, so it stays one constant-rate
   compression. The first probe that is mechanically stable with a pressure above the
   top of the fit window (3 x the window's top rung, as ``extrapolate``'s compress
   preparation) ends the compression.
3. **Pressure ladder.** From that probe the packing is decompressed (diameters shrunk)
   along one branch down a ladder of pressures to ``pressure_floor``, each rung relaxed
   until stable: exactly ``extrapolate``'s ladder and fit
   (:func:`loosejam.jamming.protocols.extrapolate.decompress_and_fit`: rungs
   ``steps_per_decade`` per decade over the lowest ``fit_decades``, coarser above, a
   step that unjams retried at half the distance). phi_J is the p -> 0 limit of the
   least-squares line p^(2/3) = a (phi - phi_J) through the rungs of the lowest decade,
   phi_j_err its standard error (the fit's residuals, propagated). A ladder that
   collapses above the floor (:func:`lowest_rung_if_collapsed`: frictional packings
   near jamming often do) gives instead the lowest phi at which the packing was found
   stable, usually the compression's bisected onset ``phi_onset``.

**Relaxation and stability.** A probe or rung is relaxed with frictional FIRE
(:mod:`loosejam.dem.frictional_fire`: inertial relaxation of v and w, springs carried,
no damping) until it is *stable*: max_i |F_i| and max_i |T_i| / d_i below
``friction_force_tol`` x the mean normal contact force, and kinetic energy (translation
plus rotation) below ``friction_ke_tol`` x the contact energy; or *unjammed*: energy per
particle below ``energy_tol``, or the pressure below 1 % of ``pressure_floor`` after
its first ``max_steps`` / 20 steps (a collapsing packing loses its pressure long before
its last overlaps decay); or capped at ``max_steps`` (counted, kept if jammed). The
first time step is ``dt_factor`` / sqrt(k) at the expected mean contact force, FIRE's
dt_max 10 times that.

With ``friction_mu`` = 0 the scene has no friction effect (nothing frictional is
compiled or stored) and the same steps run frictionless. Observables particular to
friction (``sliding_fraction``, ``mobilisation``; ``z_backbone`` with the frictional
rattler rule) come with the Outcome (:mod:`loosejam.analysis.friction`).
Units: d_l, eps, m = 1, t0; rate 1/t0; pressure eps/d_l^3 (Hertz).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...analysis.friction import frictional_contacts
from ...analysis.observables import species_from_diameters
from ...dem import MinimiseResult, Scene, State, run_dynamics
from ...dem.effects.friction import Friction
from ...dem.frictional_fire import FireRigidState, fire_rigid_steps
from ..packing import set_phi
from .driver import (
    DEFAULTS,
    FORCE_EXPONENT,
    BudgetExceeded,
    Driver,
    DriverSettings,
    NotJammed,
    Outcome,
    ProtocolSpec,
    register_protocol,
)
from .extrapolate import decompress_and_fit

#: steps per call of the relaxation between stability checks.
RELAX_CHUNK = 200
#: the compression's relative diameter growth per call of the dynamics.
GROWTH_PER_CHUNK = 1e-4


@dataclass(frozen=True)
class FrictionSettings(DriverSettings):
    """The knobs of ``friction``: DriverSettings' plus the contact (``friction_mu``,
    ``friction_stiffness_ratio``), the damped compression (``friction_phi_start``,
    ``friction_rate`` (1/t0), ``friction_dt`` (t0), ``friction_gamma`` (m/t0),
    ``friction_probe_dphi``, ``friction_bisect_tol``, ``friction_phi_max``), the stability criteria
    (``friction_force_tol``, ``friction_ke_tol``) and ``extrapolate``'s ladder and fit
    (``pressure_floor``, ``steps_per_decade``, ``coarse_steps_per_decade``, ``rungs``,
    ``fit_decades``, ``max_dphi``). Defaults and ranges: the config schema. Raises
    ValueError as DriverSettings.
    """

    protocol: str = "friction"
    friction_mu: float = DEFAULTS["friction_mu"]
    friction_stiffness_ratio: float = DEFAULTS["friction_stiffness_ratio"]
    friction_phi_start: float = DEFAULTS["friction_phi_start"]
    friction_rate: float = DEFAULTS["friction_rate"]
    friction_dt: float = DEFAULTS["friction_dt"]
    friction_gamma: float = DEFAULTS["friction_gamma"]
    friction_probe_dphi: float = DEFAULTS["friction_probe_dphi"]
    friction_bisect_tol: float = DEFAULTS["friction_bisect_tol"]
    friction_force_tol: float = DEFAULTS["friction_force_tol"]
    friction_ke_tol: float = DEFAULTS["friction_ke_tol"]
    friction_phi_max: float = DEFAULTS["friction_phi_max"]
    pressure_floor: float = DEFAULTS["pressure_floor"]
    steps_per_decade: int = DEFAULTS["steps_per_decade"]
    coarse_steps_per_decade: float = DEFAULTS["coarse_steps_per_decade"]
    rungs: bool = DEFAULTS["rungs"]
    fit_decades: float = DEFAULTS["fit_decades"]
    max_dphi: float = DEFAULTS["max_dphi"]

    def unread(self) -> frozenset[str]:
        """The stiffness ratio without friction and ``coarse_steps_per_decade`` without
        ``rungs`` (``dt_factor`` is always read: it sets every relaxation's first step)."""
        extra = set()
        if self.friction_mu == 0.0:
            extra.add("friction_stiffness_ratio")
        if not self.rungs:
            extra.add("coarse_steps_per_decade")
        return (super().unread() - {"dt_factor"}) | extra

    # the ladder of extrapolate reads these; the frictional relaxation has one tolerance
    @property
    def law_pressure_floor(self) -> float:
        """``pressure_floor`` (Hertz units) for this law, as ``extrapolate``'s."""
        return self.pressure_floor ** (self.force_exponent / FORCE_EXPONENT["hertz"])

    @property
    def window_force_tol(self) -> float:
        return self.friction_force_tol

    @property
    def carry_force_tol(self) -> float:
        return self.friction_force_tol

    @property
    def lbfgs_handoff_tol(self) -> float:
        return 0.0

    def contact_scene(self) -> Scene:
        """The relaxation's scene: the law, the skin and friction (none at mu = 0)."""
        effects = [] if self.friction_mu == 0.0 else [
            {"name": "friction", "mu": self.friction_mu,
             "stiffness_ratio": self.friction_stiffness_ratio}]
        return Scene.from_config({"law": self.law, "skin": self.skin, "effects": effects})

    def compression_scene(self) -> Scene:
        """The compression's scene: the contact scene plus viscous damping on v and w."""
        base = self.contact_scene()
        damping = {"name": "viscous_damping", "gamma": self.friction_gamma}
        effects = [damping] + ([] if self.friction_mu == 0.0 else [
            {"name": "friction", "mu": self.friction_mu,
             "stiffness_ratio": self.friction_stiffness_ratio}])
        return Scene.from_config({"law": self.law, "skin": base.skin, "effects": effects})


class FrictionalRelaxer:
    """The ladder's "minimiser" for frictional packings: relaxes a state to stability.

    It offers what :func:`~loosejam.jamming.protocols.extrapolate.decompress_and_fit`
    calls on a Driver (``settings``, ``minimise``, ``jammed``, ``report``) and books its
    steps as force evaluations on the protocol's ``driver`` (one budget). The last
    relaxation's sliding fraction and largest torque are kept for the progress lines.
    """

    def __init__(self, driver: Driver):
        self.driver = driver
        self.settings: FrictionSettings = driver.settings
        self.scene = self.settings.contact_scene()

    def minimise(self, state: State, force_hint: float | None = None, decide: bool = False,
                 force_tol: float | None = None, dt_start: float | None = None,
                 handoff_tol: float | None = None) -> MinimiseResult:
        """Relax ``state`` in place (module docstring); ``force_hint``: the expected mean
        contact force (eps/d_l), which sets the first time step; ``force_tol``: the
        relative force and torque tolerance (None: ``friction_force_tol``). ``decide``,
        ``dt_start`` and ``handoff_tol`` are a Driver's and not used. Returns the state's
        MinimiseResult (reason "stable", "unjammed" or "max_steps"). Raises
        BudgetExceeded past the protocol's budget."""
        s = self.settings
        tol = s.friction_force_tol if force_tol is None else force_tol
        hint = force_hint if force_hint and force_hint > 0.0 else 3.0 * s.law_pressure_floor
        dt0 = min(max(s.dt_factor / math.sqrt(s.contact_stiffness(hint)), 0.02), 2.0)
        fire = replace(self.driver.scene.fire, dt_start=dt0, dt_max=10.0 * dt0,
                       dt_min=0.02 * dt0)
        fire_state = FireRigidState(dt0, fire.alpha_start)
        state.velocities = None
        state.angular_velocities = None
        steps, reason, rebuilds = 0, "max_steps", 0
        floor = 0.01 * s.law_pressure_floor
        while steps < s.max_steps:
            left = s.max_force_evaluations - self.driver.force_evaluations
            if left <= 0:
                raise BudgetExceeded(f"budget of {s.max_force_evaluations} force evaluations spent")
            chunk = min(RELAX_CHUNK, s.max_steps - steps, left)
            step = fire_rigid_steps(state, self.scene, fire, fire_state, chunk)
            steps += chunk
            rebuilds += step.n_rebuilds
            self.driver.force_evaluations += chunk
            if step.energy / state.n < s.energy_tol or (
                    step.pressure < floor and steps >= s.max_steps // 20):
                reason = "unjammed"
                break
            mean_force = step.mean_contact_force
            max_force = float(np.sqrt(np.max(np.einsum("ij,ij->i", step.forces, step.forces))))
            torque = np.sqrt(np.einsum("ij,ij->i", step.torques, step.torques)) / state.diameters
            if (max_force < tol * mean_force and float(torque.max()) < tol * mean_force
                    and step.kinetic_energy < s.friction_ke_tol * step.energy):
                reason = "stable"
                break
        self.driver.minimisations += 1
        if reason == "max_steps":
            self.driver.capped_minimisations += 1
        state.velocities = None
        state.angular_velocities = None
        self.last = step
        return MinimiseResult(
            energy=step.energy, energy_per_particle=step.energy / state.n,
            pressure=step.pressure, stress=step.stress, max_force=max_force if reason != "unjammed"
            else 0.0, mean_contact_force=step.mean_contact_force, n_contacts=step.n_contacts,
            steps=steps, force_evaluations=steps, n_rebuilds=rebuilds,
            converged=reason != "max_steps", reason=reason)

    def jammed(self, result: MinimiseResult) -> bool:
        """Jammed: not found unjammed, and an energy above energy_tol per particle."""
        return result.reason != "unjammed" and self.driver.jammed(result)

    def report(self, phase: str, state: State, result: MinimiseResult, force: bool = False):
        """The driver's progress line."""
        self.driver.report(phase, state, result, force)


def _grow(state: State, scene: Scene, s: FrictionSettings, driver: Driver, n_chunk: int,
          target: float) -> None:
    # The damped compression until phi reaches ``target``: chunks of n_chunk steps, each
    # after an affine growth by exp(rate dt n_chunk); the last chunk is shortened so
    # that phi lands on the target to within one step's growth.
    step_growth = s.friction_rate * s.friction_dt
    while state.phi < target * (1.0 - 1e-12):
        if driver.force_evaluations >= s.max_force_evaluations:
            raise BudgetExceeded(f"budget of {s.max_force_evaluations} force evaluations spent")
        needed = math.log(target / state.phi) / 3.0 / step_growth
        n = max(1, min(n_chunk, math.ceil(needed - 1e-9)))
        state.scale_diameters(math.exp(step_growth * n))
        run_dynamics(state, scene, n_steps=n, dt=s.friction_dt)
        driver.force_evaluations += n


def compress(driver: Driver, relaxer: FrictionalRelaxer, state: State
             ) -> tuple[float, float, State, MinimiseResult]:
    """The damped compression of ``state`` (in place) with relaxed probes (module
    docstring, step 2).

    Probes every ``friction_probe_dphi`` find the first stable (jammed) probe; the onset
    is then bisected on the compression itself (the moving state at the last unjammed
    probe is kept, compressed on to the bracket's midpoint and probed there) until the
    bracket is narrower than ``friction_bisect_tol`` or than one time step's growth
    (3 ``friction_rate`` ``friction_dt`` phi). From the first jammed moving state
    the compression goes on, probed every ``friction_probe_dphi`` / 4, to the first
    stable probe above the fit window. Returns (phi_onset, its bracket's half width,
    that probe, its result). Raises NotJammed past ``friction_phi_max``, BudgetExceeded
    past the budget.
    """
    s: FrictionSettings = driver.settings
    scene = s.compression_scene()
    n_chunk = max(10, round(GROWTH_PER_CHUNK / (s.friction_rate * s.friction_dt)))
    top = 3.0 * s.law_pressure_floor * 10.0 ** s.fit_decades

    def probe(moving: State) -> tuple[State, MinimiseResult, bool]:
        copy = moving.copy()
        result = relaxer.minimise(copy, 3.0 * top)
        driver.report("compress", copy, result, force=True)
        return copy, result, relaxer.jammed(result) and result.reason == "stable"

    def give_up():
        return NotJammed(f"the compression reached friction_phi_max={s.friction_phi_max} "
                         "without a stable probe")

    low, phi_low = state.copy(), state.phi
    while True:
        _grow(state, scene, s, driver, n_chunk, state.phi + s.friction_probe_dphi)
        if state.phi >= s.friction_phi_max:
            raise give_up()
        found, result, stable = probe(state)
        if stable:
            break
        low, phi_low = state.copy(), state.phi
    high, phi_high = state, state.phi
    while phi_high - phi_low > s.friction_bisect_tol:
        moving = low.copy()
        _grow(moving, scene, s, driver, n_chunk, 0.5 * (phi_low + phi_high))
        if moving.phi >= phi_high:
            break  # the bracket is one time step of growth wide
        candidate, candidate_result, stable = probe(moving)
        if stable:
            high, phi_high, found, result = moving, moving.phi, candidate, candidate_result
        else:
            low, phi_low = moving, moving.phi
    onset, onset_err = phi_high, 0.5 * (phi_high - phi_low)
    state = high
    while not result.pressure >= top:
        _grow(state, scene, s, driver, n_chunk, state.phi + 0.25 * s.friction_probe_dphi)
        if state.phi >= s.friction_phi_max:
            raise give_up()
        candidate, candidate_result, stable = probe(state)
        if stable:
            found, result = candidate, candidate_result
    return onset, onset_err, found, result


def run(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
    """The protocol: shrink to ``friction_phi_start``, :func:`compress`, then the ladder
    and fit of ``extrapolate`` with the frictional relaxation; the Outcome carries the
    frictional observables (:func:`frictional_outcome`)."""
    s: FrictionSettings = driver.settings
    if state.phi > s.friction_phi_start:
        set_phi(state, s.friction_phi_start)
    state.velocities = None
    relaxer = FrictionalRelaxer(driver)
    onset, onset_err, prepared, prepared_result = compress(driver, relaxer, state)
    driver.report("prepared", prepared, prepared_result, force=True)
    outcome = lowest_rung_if_collapsed(s, decompress_and_fit(relaxer, prepared, prepared_result),
                                       onset, onset_err)
    outcome = frictional_outcome(s, outcome)
    outcome.observables.update(phi_onset=onset, phi_onset_err=onset_err)
    return outcome


def lowest_rung_if_collapsed(s: FrictionSettings, outcome: Outcome, onset: float = math.inf,
                             onset_err: float = math.nan) -> Outcome:
    """phi_J of a ladder that could not reach the floor: the lowest stable state found.

    A frictional packing decompressed toward jamming may collapse (every further step,
    however small, relaxes to an unjammed state): contacts lose normal force as
    h^(3/2) but their springs' tangential force only as h^(1/2), so contacts slide
    and the network fails. The branch then ends above the floor, and the p -> 0 fit
    would extrapolate past the point where the packing exists. phi_J is then the
    lowest packing fraction at which the protocol found the packing stable: the
    compression's onset ``onset`` (bisected, error ``onset_err``) if it lies below the
    lowest rung, else the lowest rung with its distance to the fit's zero as the error
    (how far the branch's p -> 0 limit lies below it); the reason says which. A ladder
    that reached the floor (within half a rung) keeps the fit.
    """
    final = outcome.final
    reached = 10.0 ** (0.5 / s.steps_per_decade) * s.law_pressure_floor
    if final is None or final.pressure <= reached * (1.0 + 1e-9):
        return outcome
    fitted = outcome.phi_j
    where = f"ladder collapsed below p={final.pressure:.2e}: phi_J is"
    if onset < outcome.state.phi:
        outcome.phi_j, outcome.phi_j_err = onset, onset_err
        outcome.reason = f"{where} the compression's onset"
        return outcome
    outcome.phi_j = outcome.state.phi
    outcome.phi_j_err = abs(outcome.state.phi - fitted) if math.isfinite(fitted) else math.nan
    outcome.reason = f"{where} the lowest stable rung"
    return outcome


def frictional_outcome(s: FrictionSettings, outcome: Outcome) -> Outcome:
    """``outcome`` with the frictional observables of its final state in
    ``outcome.observables`` (z_backbone, n_backbone, n_rattlers, n_rattlers_small,
    n_rattlers_large by the frictional rattler rule; sliding_fraction, mobilisation)."""
    state = outcome.state
    fc = frictional_contacts(
        state.positions, state.diameters, state.box, species_from_diameters(state.diameters),
        state.pair_state, Friction(s.friction_mu, s.friction_stiffness_ratio))
    outcome.observables = fc._asdict()
    return outcome


register_protocol(ProtocolSpec(name="friction", settings=FrictionSettings, run=run))
