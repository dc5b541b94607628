"""Protocols that locate the jamming point phi_J of one packing.

Every protocol starts from the same state: uniformly random positions from the seed
at ``phi_start`` (an infinitely fast quench, O'Hern et al. PRE 68, 011306 (2003)),
minimised. A state counts as *unjammed* when FIRE brings its energy per particle
below ``energy_tol`` (1e-16 eps), *jammed* when FIRE converges on forces
(max |F_i| < force_tol <|F_ij|>) with a higher energy. The protocols:

* ``bisect``: O'Hern bisection. Compress in steps of ``dphi_start``; on the first
  jammed trial, go back to the last unjammed state and halve the step; always
  restart from the last unjammed state; stop when the step is below
  ``bisect_tol``. phi_J is the midpoint of the last unjammed and jammed fractions,
  its uncertainty half their distance. Expensive: its last minimisations sit at
  phi_J, where FIRE slows down critically.
* ``extrapolate``: prepare a jammed state, then decompress in steps with a
  minimisation each, aiming at fixed pressure rungs (``rungs``) spaced
  ``steps_per_decade`` per decade over the lowest decade, down to and ending on
  ``pressure_floor``, and ``coarse_steps_per_decade`` above it (those points only
  carry the branch down), and fit p^(1/alpha) = a (phi - phi_J) (alpha = 3/2 for
  Hertz, 1 for harmonic; O'Hern 2003) on the points of the lowest ``fit_decades``.
  No minimisation sits at phi_J. Preparations (``preparation``):
  ``quench``: jump from the minimised start straight to ``quench_phi`` (above
  jamming) and minimise; ``compress``: the bisection's own step compression up to
  its first jammed state.
* ``paper_z6`` (formerly ``paper``): the paper's rule, quasi-static: uniaxial
  compression along z in strain steps with a minimisation each, until Z over all
  particles (rattlers included) reaches ``paper_z_target`` = 6; phi is interpolated
  linearly in Z between the last two steps. It is offered to measure its bias, not
  as a definition of phi_J.
* ``paper_md_z6`` and ``paper_md_knee``: the paper's rule as a DEM runs it, a damped
  uniaxial compression at a constant strain rate (:mod:`loosejam.jamming.dynamic`),
  stopped where the relaxed Z reaches 6, or at the knee of Z(phi). One compression
  gives both values.

Units: packing fractions dimensionless; pressure in eps/d_l^3; energies in eps.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

import numpy as np

from ..config import check_protocol_settings, settings_defaults
from ..dem import MinimiseResult, Scene, State, contacts, minimise
from ..dem.lbfgs import polish
from .packing import set_phi

PROTOCOLS = ("extrapolate", "bisect", "paper_z6", "paper_md_z6", "paper_md_knee")
#: the damped-dynamics protocols (one compression gives both stopping values).
MD_PROTOCOLS = ("paper_md_z6", "paper_md_knee")
PREPARATIONS = ("quench", "compress")
#: settings that only some protocols read (``md_*``: the damped compression's): the
#: packing's key and settings record leave them out for the others, so tuning the paper
#: rules never invalidates the archived default packings.
_READ_ONLY_BY = {"strain_step": ("paper_z6",), "paper_z6_count": ("paper_z6",),
                 "paper_z_target": ("paper_z6", *MD_PROTOCOLS)}


#: Every field's default, read from the config schema (its one definition).
_DEFAULTS = settings_defaults()
#: alpha in p ~ (phi - phi_J)^alpha and F ~ h^alpha of each contact law (O'Hern 2003).
FORCE_EXPONENT = {"hertz": 1.5, "harmonic": 1.0}
#: the law whose units ``pressure_floor`` is given in.
_FLOOR_LAW = "hertz"


@dataclass(frozen=True)
class ProtocolSettings:
    """Every knob of the jamming protocols.

    Types, ranges, defaults and a description of each field are in the config schema
    (``simulation.protocol_settings`` plus ``law`` and ``protocol`` of
    ``loosejam/schemas/config.schema.yaml``), their one definition: the defaults here
    are read from it, and ``__post_init__`` checks the schema's rules
    (``loosejam.config.check_protocol_settings``).

    Minimiser: ``force_tol`` (relative to the mean contact force), ``energy_tol``
    (per particle, eps), ``max_steps`` per minimisation, ``max_force_evaluations``
    in total (the budget; past it the packing is "not converged"), ``skin``,
    ``adaptive_dt``, ``dt_factor``, ``fire`` (FIRE parameters).
    Start: ``phi_start``. Compression (bisect, compress preparation): ``dphi_start``,
    ``bisect_tol``. Extrapolation: ``preparation``, ``quench_phi``,
    ``pressure_floor``, ``steps_per_decade``, ``fit_decades``, ``max_dphi``, and the
    cost levers (commented where they are defined): ``rungs``,
    ``coarse_steps_per_decade``, ``quench_force_tol``, ``carry_force_tol``,
    ``window_force_tol``, ``lbfgs_handoff_tol``, ``quench_dt_start``.
    Paper rule: ``strain_step`` (relative change of L_z per step), ``paper_z_target``,
    ``paper_z6_count`` ("any" overlap or "above_h_min", see :func:`uniaxial_to_z`).
    Damped compression (paper_md_*; see :func:`loosejam.jamming.dynamic.compress`):
    ``md_strain_rate`` (1/t0), ``md_dt`` (t0), ``md_gamma`` (m/t0),
    ``md_chunk_strain``, ``md_sample_dphi``, ``md_probe_z``, ``md_probe_every``,
    ``md_relax_force_tol``, ``md_relax_max_steps``, ``md_h_min``, ``md_knee_fraction``,
    ``md_phi_max``.

    Raises ValueError naming the field for an out-of-range value.
    """

    protocol: str = _DEFAULTS["protocol"]
    law: str = _DEFAULTS["law"]
    phi_start: float = _DEFAULTS["phi_start"]
    force_tol: float = _DEFAULTS["force_tol"]
    energy_tol: float = _DEFAULTS["energy_tol"]
    max_steps: int = _DEFAULTS["max_steps"]
    max_force_evaluations: int = _DEFAULTS["max_force_evaluations"]
    skin: float = _DEFAULTS["skin"]
    # compression (bisect and the 'compress' preparation)
    dphi_start: float = _DEFAULTS["dphi_start"]
    bisect_tol: float = _DEFAULTS["bisect_tol"]
    # extrapolation
    preparation: str = _DEFAULTS["preparation"]
    quench_phi: float = _DEFAULTS["quench_phi"]
    pressure_floor: float = _DEFAULTS["pressure_floor"]
    steps_per_decade: int = _DEFAULTS["steps_per_decade"]
    fit_decades: float = _DEFAULTS["fit_decades"]
    max_dphi: float = _DEFAULTS["max_dphi"]
    # paper rule
    strain_step: float = _DEFAULTS["strain_step"]
    paper_z_target: float = _DEFAULTS["paper_z_target"]
    paper_z6_count: str = _DEFAULTS["paper_z6_count"]
    # damped uniaxial compression (paper_md_z6, paper_md_knee)
    md_strain_rate: float = _DEFAULTS["md_strain_rate"]
    md_dt: float = _DEFAULTS["md_dt"]
    md_gamma: float = _DEFAULTS["md_gamma"]
    md_chunk_strain: float = _DEFAULTS["md_chunk_strain"]
    md_sample_dphi: float = _DEFAULTS["md_sample_dphi"]
    md_probe_z: float = _DEFAULTS["md_probe_z"]
    md_probe_every: int = _DEFAULTS["md_probe_every"]
    md_relax_force_tol: float = _DEFAULTS["md_relax_force_tol"]
    md_relax_max_steps: int = _DEFAULTS["md_relax_max_steps"]
    md_h_min: float = _DEFAULTS["md_h_min"]
    md_knee_fraction: float = _DEFAULTS["md_knee_fraction"]
    md_phi_max: float = _DEFAULTS["md_phi_max"]
    # FIRE time step scaled to the contact stiffness (see Driver.minimise)
    adaptive_dt: bool = _DEFAULTS["adaptive_dt"]
    dt_factor: float = _DEFAULTS["dt_factor"]
    fire: dict[str, Any] = field(default_factory=lambda: dict(_DEFAULTS["fire"]))

    # Cost levers of the extrapolation (issue #17; see decompress_and_fit), on by
    # default: together they halve the force evaluations per N = 5000 packing (median
    # over mono and (0.9, 0.1), seeds 1-5: 114027, no minimisation capped; the
    # measurements and the rejected levers are in docs/jamming.md, "Cost").
    # coarse_steps_per_decade: pressure rungs per decade above the fit window (0: the
    # same as steps_per_decade; < 1: straight at the window's top, max_dphi permitting);
    # points there only carry the branch to the window.
    coarse_steps_per_decade: float = _DEFAULTS["coarse_steps_per_decade"]
    # rungs: aim every step at a fixed rung floor * 10^(k / steps_per_decade) (the last
    # one the floor itself), and fit the rungs of the lowest fit_decades; without it the
    # ladder is relative to the last pressure reached and may end with a tiny extra step.
    rungs: bool = _DEFAULTS["rungs"]
    # quench_force_tol: force tolerance of the quench's own minimisation (0: force_tol);
    # its state only starts the branch, far above the fit window. It is part of the
    # preparation, as quench_phi is: a much shorter quench minimisation ages the packing
    # less (3e-2 instead of 1e-3 moved phi_J by -1.2e-3 for (0.9, 0.1) seed 1 but by
    # +3.7e-5 for mono), so the precision notch force_tol/10 leaves it alone.
    quench_force_tol: float = _DEFAULTS["quench_force_tol"]
    # carry_force_tol, window_force_tol: force tolerances (0: force_tol) of the
    # decompression steps above the fine rungs (they carry the branch down, part of the
    # preparation like the quench: 1e-3 instead of 1e-4 there moves phi_J by up to 1e-4
    # per sample) and of the steps onto the fine rungs (the measured points). A state at
    # 1e-3 has its pressure to ~1e-3 relative, but it is a state in the middle of the
    # slow rearrangement after a decompression, and the next step starts from it: the
    # fitted points need 1e-4 for 1e-5 in phi_J (FIRE to 1e-3 there moved phi_J by up
    # to 3.2e-5 at N = 5000; docs/jamming.md, "Internal precision").
    carry_force_tol: float = _DEFAULTS["carry_force_tol"]
    window_force_tol: float = _DEFAULTS["window_force_tol"]
    # lbfgs_handoff_tol: every decompression step whose tolerance is below it runs FIRE
    # to this relative force and then the L-BFGS polish (loosejam.dem.lbfgs) on to its
    # tolerance; 0: FIRE all the way. FIRE removes the rearrangement a step starts;
    # what follows is a creep along soft modes, which L-BFGS learns: with it the fitted
    # points reach 1e-4 for about the evaluations FIRE spends to reach 1e-3 (N = 5000,
    # mono and (0.9, 0.1), seeds 1-2: 79109-115577 against 93932-142771; FIRE to 1e-4:
    # 170980 for mono seed 1). The quench stays FIRE's (its inertia is part of the
    # preparation, see quench_dt_start).
    lbfgs_handoff_tol: float = _DEFAULTS["lbfgs_handoff_tol"]
    # quench_dt_start: FIRE's first time step (t0) in the quench's minimisation (0: the
    # scene's, 0.02; dt_max = 10 dt_start); unless the fire dict fixes dt_start. Off by
    # default: 0.07 cut the quench's evaluations 2.5x (N = 2000) but its inertia
    # orders small packings (N = 64 mono seed 10: Q6 = 0.43, phi_J = 0.673 against
    # Q6 = 0.15, 0.633 with 0.02), and a partly ordered mono reference fakes a valley.
    quench_dt_start: float = _DEFAULTS["quench_dt_start"]

    def __post_init__(self) -> None:
        check_protocol_settings(asdict(self))

    @classmethod
    def from_mapping(cls, values: dict[str, Any]) -> ProtocolSettings:
        """Settings from a mapping; unknown keys raise ValueError naming them."""
        names = {f.name for f in fields(cls)}
        unknown = set(values) - names
        if unknown:
            raise ValueError(f"unknown protocol settings {sorted(unknown)}")
        return cls(**values)

    def with_(self, **changes: Any) -> ProtocolSettings:
        """A copy with some fields changed."""
        return replace(self, **changes)

    @property
    def law_pressure_floor(self) -> float:
        """The floor for this law: ``pressure_floor`` is in Hertz units.

        p ~ h^alpha (``force_exponent``): the floor with the same overlap scale h is
        pressure_floor^(alpha / alpha_Hertz), i.e. pressure_floor^(2/3) for harmonic
        contacts. (A harmonic floor of 3e-7 would ask FIRE for forces below the
        round-off of positions, ~1e-15 d_l times a stiffness of 1.)
        """
        return self.pressure_floor ** (self.force_exponent / FORCE_EXPONENT[_FLOOR_LAW])

    @property
    def force_exponent(self) -> float:
        """alpha in p ~ (phi - phi_J)^alpha: 3/2 for Hertz, 1 for harmonic."""
        return FORCE_EXPONENT[self.law]

    def contact_stiffness(self, mean_force: float) -> float:
        """dF/dh at the overlap where the contact force is ``mean_force`` (eps/d_l).

        F = h^alpha gives k = alpha F^((alpha - 1)/alpha): 1.5 F^(1/3) for Hertz,
        1 for harmonic contacts (eps/d_l^2).
        """
        alpha = self.force_exponent
        return alpha * mean_force ** ((alpha - 1.0) / alpha)


def settings_read(settings: ProtocolSettings) -> dict[str, Any]:
    """The fields of ``settings`` (name -> value) that its protocol reads.

    All fields but the ``md_*`` ones (read by ``paper_md_z6``/``paper_md_knee`` only) and
    the paper rule's ``strain_step``, ``paper_z6_count``, ``paper_z_target`` for the
    protocols that do not read them. What a packing's key hashes and its file records.
    """
    out = {}
    for name, value in asdict(settings).items():
        if name.startswith("md_"):
            readers = MD_PROTOCOLS
        else:
            readers = _READ_ONLY_BY.get(name, PROTOCOLS)
        if settings.protocol in readers:
            out[name] = value
    return out


class _Stderr:
    """The ``progress`` default: ``sys.stderr`` as it is when the protocol runs.

    A default ``progress=sys.stderr`` would bind the stream at import time, so a
    script that points ``sys.stderr`` at its log after importing loosejam would
    still print to the terminal.
    """

    def __repr__(self) -> str:
        return "STDERR"


#: ``progress=STDERR``: progress lines to sys.stderr, looked up at call time.
STDERR = _Stderr()


def progress_stream(progress):
    """The stream ``progress`` stands for: sys.stderr now for STDERR, else itself.

    None means no progress lines.
    """
    return sys.stderr if progress is STDERR else progress


class BudgetExceeded(RuntimeError):
    """The protocol ran out of force evaluations."""


@dataclass
class Outcome:
    """What a protocol found. phi_j is NaN unless status is 'ok'."""

    phi_j: float
    phi_j_err: float
    state: State
    final: MinimiseResult | None
    status: str = "ok"
    reason: str = ""
    trace: list[tuple[float, float]] = field(default_factory=list)
    capped_minimisations: int = 0


class Driver:
    """Runs minimisations for one protocol and keeps the books (budget, progress)."""

    def __init__(self, settings: ProtocolSettings, label: str = "", progress=STDERR):
        self.settings = settings
        self.scene = Scene.from_config(
            {"law": settings.law, "skin": settings.skin, "fire": dict(settings.fire)}
        )
        self.force_evaluations = 0
        self.minimisations = 0
        self.unconverged = 0
        # minimisations that stopped at max_steps (the packing records it; issue #17)
        self.capped_minimisations = 0
        self.label = label
        self._progress = progress_stream(progress)
        self._last_report = -math.inf

    def _scene_for(self, force_hint: float | None) -> Scene:
        # Hertz contacts soften as the overlap h -> 0 (stiffness k = 1.5 sqrt(h) eps/d^2),
        # so a fixed dt that is stable at h ~ 0.1 is ~30x too small near p ~ 1e-6,
        # where FIRE then needs 1e5 steps. Scale dt_start (and dt_max = 10 dt_start)
        # with 1/sqrt(k) from the expected mean contact force f ~ h^(3/2). Velocity
        # Verlet is stable below dt ~ 2/omega_max ~ 0.54/sqrt(k) (about ten contacts
        # of up to 1.4 k); dt_factor = 0.025 keeps dt_max at half of that. 0.05 sat on
        # the limit and let FIRE oscillate for 5e4 steps on some packings.
        s = self.settings
        if not s.adaptive_dt or "dt_start" in s.fire or force_hint is None or force_hint <= 0:
            return self.scene
        stiffness = s.contact_stiffness(force_hint)
        dt_start = min(max(s.dt_factor / math.sqrt(stiffness), 0.02), 2.0)
        fire = replace(self.scene.fire, dt_start=dt_start)
        return replace(self.scene, fire=fire)

    def minimise(
        self, state: State, force_hint: float | None = None, decide: bool = False,
        force_tol: float | None = None, dt_start: float | None = None,
        handoff_tol: float | None = None,
    ) -> MinimiseResult:
        """Minimise ``state`` in place; raise BudgetExceeded past the budget.

        ``force_hint``: the expected mean contact force (eps/d_l), which sets the FIRE
        time step when ``adaptive_dt``; None keeps the scene's dt. ``decide``: the
        caller must know jammed from unjammed (bisection, the start), so FIRE is run
        in chunks of ``max_steps`` until it converges: an unjammed state near phi_J
        relaxes slowly, and stopping it early would call it jammed. Each further
        chunk takes its time step from the mean contact force of the previous one.
        ``force_tol``: this minimisation's relative force tolerance (None: the
        settings'). ``dt_start``: FIRE's first time step (t0) instead of the one from
        the hint (ignored when the settings' fire dict fixes it). A minimisation that
        stops at ``max_steps`` is counted in ``capped_minimisations`` (a ``decide``
        chunk that is continued is not). ``handoff_tol``: if the tolerance is below it,
        FIRE stops at ``handoff_tol`` and an L-BFGS polish (:func:`loosejam.dem.lbfgs.
        polish`) takes a jammed state on to the tolerance (an unjammed one is done);
        the result then counts the steps and evaluations of both.
        """
        tol = self.settings.force_tol if force_tol is None else force_tol
        polish_to = None
        if handoff_tol and tol < handoff_tol:
            polish_to, tol = tol, handoff_tol
        result = self._fire(state, force_hint, decide, tol, dt_start)
        if polish_to is not None and result.converged and self.jammed(result):
            result = self._polish(state, result, polish_to)
        return result

    def _fire(self, state: State, force_hint: float | None, decide: bool, tol: float,
              dt_start: float | None) -> MinimiseResult:
        s = self.settings
        while True:
            left = self._left()
            scene = self._scene_for(force_hint)
            if dt_start is not None and "dt_start" not in s.fire:
                scene = replace(scene, fire=replace(scene.fire, dt_start=dt_start))
            result = minimise(
                state, scene, max_steps=min(s.max_steps, left),
                force_tol=tol, energy_tol=s.energy_tol,
            )
            self.force_evaluations += result.force_evaluations
            self.minimisations += 1
            if result.converged or not decide:
                break
            # The next chunk starts where this one stopped, so its time step follows
            # the contact forces reached so far: a state jamming from an unjammed
            # start (no hint) would otherwise keep the stiff start's small dt for
            # every chunk (the paper rule at N = 5000 stalled for an hour this way).
            if result.mean_contact_force > 0.0:
                force_hint = result.mean_contact_force
        self._count(result)
        return result

    def _polish(self, state: State, fired: MinimiseResult, tol: float) -> MinimiseResult:
        # L-BFGS from where FIRE stopped, under the same budget and step cap.
        s = self.settings
        result = polish(state, self.scene, max_steps=min(s.max_steps, self._left()),
                        force_tol=tol, energy_tol=s.energy_tol)
        self.force_evaluations += result.force_evaluations
        self.minimisations += 1
        self._count(result)
        return replace(result, steps=fired.steps + result.steps,
                       force_evaluations=fired.force_evaluations + result.force_evaluations,
                       n_rebuilds=fired.n_rebuilds + result.n_rebuilds)

    def _left(self) -> int:
        # force evaluations left in the budget; raises BudgetExceeded at none
        left = self.settings.max_force_evaluations - self.force_evaluations
        if left <= 0:
            raise BudgetExceeded(
                f"budget of {self.settings.max_force_evaluations} force evaluations spent")
        return left

    def _count(self, result: MinimiseResult) -> None:
        # books of one finished minimisation: capped, unconverged, budget spent
        if result.reason == "max_steps":
            self.capped_minimisations += 1
        if not result.converged:
            self.unconverged += 1
            if self.force_evaluations >= self.settings.max_force_evaluations:
                raise BudgetExceeded(f"budget of {self.settings.max_force_evaluations} "
                                     "force evaluations spent")

    def jammed(self, result: MinimiseResult) -> bool:
        """Jammed: the minimum keeps an energy above energy_tol per particle."""
        return result.energy_per_particle >= self.settings.energy_tol

    def report(self, phase: str, state: State, result: MinimiseResult, force: bool = False):
        """Progress line on stderr, at most one every 2 s unless ``force``."""
        now = time.monotonic()
        if self._progress is None or (not force and now - self._last_report < 2.0):
            return
        self._last_report = now
        print(
            f"[jam{self.label}] {phase:<11} phi={state.phi:.7f} p={result.pressure:.3e} "
            f"E/N={result.energy_per_particle:.2e} steps={result.steps} "
            f"evals={self.force_evaluations}",
            file=self._progress, flush=True,
        )


def _trial(
    driver: Driver, state: State, phi: float, force_hint: float | None = None,
    decide: bool = False,
) -> tuple[State, MinimiseResult]:
    trial = state.copy()
    set_phi(trial, phi)
    return trial, driver.minimise(trial, force_hint, decide=decide)


def bisect(driver: Driver, state: State, start: MinimiseResult, *, first_jam_only=False,
           on_bracket=None):
    """O'Hern bisection on phi, restarting from the last unjammed state.

    Returns (phi_low, phi_high, jammed_state, jammed_result): the last unjammed and
    the last jammed fraction (phi_high - phi_low < bisect_tol unless
    ``first_jam_only``, which stops at the first jammed trial). ``on_bracket``, if
    given, is called as ``on_bracket(phi_low, phi_high, force_evaluations)`` after
    every trial once a bracket exists: a bisection to a looser tolerance is exactly
    this one stopped earlier, so one run measures every tolerance (accuracy study).
    """
    s = driver.settings
    if driver.jammed(start):
        raise ValueError("the start is already jammed: lower phi_start")
    unjammed, phi_low = state, state.phi
    dphi = s.dphi_start
    jammed_state, jammed_result, phi_high = None, None, math.nan
    while True:
        trial, result = _trial(driver, unjammed, phi_low + dphi, decide=True)
        if driver.jammed(result):
            jammed_state, jammed_result, phi_high = trial, result, phi_low + dphi
            driver.report("bisect", trial, result)
            if first_jam_only:
                return phi_low, phi_high, jammed_state, jammed_result
        else:
            unjammed, phi_low = trial, phi_low + dphi
            driver.report("compress", trial, result)
        if jammed_state is not None:
            if on_bracket is not None:
                on_bracket(phi_low, phi_high, driver.force_evaluations)
            # Bracket [phi_low, phi_high]: the next trial is its midpoint.
            if phi_high - phi_low <= s.bisect_tol:
                return phi_low, phi_high, jammed_state, jammed_result
            dphi = 0.5 * (phi_high - phi_low)


def _fit(points: np.ndarray, exponent: float) -> tuple[float, float, float]:
    """Least-squares fit p^(1/alpha) = a (phi - phi_J) -> (phi_J, its std. error, a)."""
    phi = points[:, 0]
    y = points[:, 1] ** (1.0 / exponent)
    if phi.size < 2:
        return math.nan, math.nan, math.nan
    design = np.column_stack([phi, np.ones_like(phi)])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    slope, intercept = coef
    phi_j = -intercept / slope
    if phi.size == 2:
        return float(phi_j), math.nan, float(slope)  # two points: no error estimate
    residual = y - design @ coef
    sigma2 = float(residual @ residual) / (phi.size - 2)
    cov = sigma2 * np.linalg.inv(design.T @ design)
    # phi_J = -b/a: propagate the covariance of (a, b).
    grad = np.array([intercept / slope**2, -1.0 / slope])
    err = math.sqrt(max(float(grad @ cov @ grad), 0.0))
    return float(phi_j), err, float(slope)


def _window_rungs(s: ProtocolSettings) -> int:
    """Index k_fit of the highest fine rung inside the fit window: floor(spd * fit_decades)."""
    return math.floor(s.steps_per_decade * s.fit_decades + 1e-9)


def _fine_top(s: ProtocolSettings) -> float:
    """The highest target pressure (eps/d_l^3) of a measured point, for the tolerances.

    With ``rungs``: the top fine rung floor * 10^(max(k_fit, steps_per_decade) /
    steps_per_decade) (:func:`_rung_target`; the same for every fit_decades <= 1),
    with a relative margin of 1e-9 for round-off; else the fit window's top
    floor * 10^fit_decades (with the margin of :func:`fit_points`).
    """
    floor = s.law_pressure_floor
    if s.rungs:
        k_top = max(_window_rungs(s), s.steps_per_decade)
        return floor * 10.0 ** (k_top / s.steps_per_decade) * (1.0 + 1e-9)
    return floor * 10.0**s.fit_decades * 1.0001


def _rung_target(s: ProtocolSettings, pressure: float) -> float:
    """The next pressure to aim at from ``pressure`` (eps/d_l^3), for ``rungs``.

    Fine rungs floor * 10^(k / steps_per_decade), k = 0, ..., k_top with k_top =
    max(k_fit, steps_per_decade) (:func:`_window_rungs`): at least one decade, so that
    a narrower fit window follows the same path and only fits fewer points; above
    them coarse rungs p_top * 10^(k / coarse), coarse = ``coarse_steps_per_decade``
    (steps_per_decade when 0; below 1 the first coarse rung is p_top itself, so the
    descent goes straight to p_top, ``max_dphi`` permitting). The target is the
    highest rung below ``pressure`` divided by the square root of its rung ratio, so
    that a landing somewhat above a rung counts as that rung (no tiny step to it).
    """
    floor = s.law_pressure_floor
    fine = s.steps_per_decade
    coarse = s.coarse_steps_per_decade or fine
    top = floor * 10.0 ** (max(_window_rungs(s), fine) / fine)
    margin = 10.0 ** (0.5 / fine)  # half a fine rung, in log p
    if pressure > top * margin:
        k = math.ceil(math.log10(pressure / top) * coarse - 0.5) - 1
        return _rung(top * 10.0 ** (max(k, 0) / coarse))
    k = math.ceil(math.log10(pressure / (floor * margin)) * fine) - 1
    return _rung(floor * 10.0 ** (max(k, 0) / fine))


def _rung(pressure: float) -> float:
    """``pressure`` to 12 significant digits.

    A rung reached from another anchor (the precision notch with the floor two rungs
    lower) then has the same bits, so the two ladders take the same path.
    """
    return float(f"{pressure:.12g}")


def decompress_and_fit(
    driver: Driver, state: State, result: MinimiseResult, slope_from=None
) -> Outcome:
    """Decompress a jammed ``state`` to the pressure floor and extrapolate p -> 0.

    Each step aims at the next pressure of a geometric ladder (``steps_per_decade``
    per decade) using the local slope of p^(1/alpha) against phi. A step that
    unjams the packing is retried at half the distance from the last jammed state
    (at most 6 times); a step never exceeds ``max_dphi``. The fit uses the points
    with p <= floor * 10^fit_decades of the one branch followed. ``slope_from``: the
    (phi, p) points of the compression that prepared the state, used only for the
    first step's slope (a barely jammed state unjams under a blind first step).

    With ``rungs`` the targets are the fixed rungs of :func:`_rung_target` (the last
    step aims at the floor; the fit points are the states within half a rung of the
    rungs k <= k_fit), and the descent stops at the first state within half a rung of
    the floor.
    """
    s = driver.settings
    alpha = s.force_exponent
    ratio = 10.0 ** (-1.0 / s.steps_per_decade)
    points = [(state.phi, result.pressure)]
    current, current_result = state, result
    floor = s.law_pressure_floor
    # there: within half a rung of the floor (rungs), else within 10 % of it
    done = 10.0 ** (0.5 / s.steps_per_decade) * floor if s.rungs else 1.1 * floor
    fine_top = _fine_top(s)
    while current_result.pressure > done:
        if s.rungs:
            target = _rung_target(s, current_result.pressure)
        else:
            target = max(current_result.pressure * ratio, floor * 0.999)
        y_now, y_target = current_result.pressure ** (1 / alpha), target ** (1 / alpha)
        known = points if len(points) >= 2 else (slope_from or [])
        if len(known) >= 2:
            (phi0, p0), (phi1, p1) = known[-2], known[-1]
            slope = (p1 ** (1 / alpha) - p0 ** (1 / alpha)) / (phi1 - phi0)
        else:
            slope = math.nan
        if not (math.isfinite(slope) and slope > 0):
            slope = y_now / 0.01  # first step: assume phi_J about 0.01 below
        dphi = min((y_now - y_target) / slope, s.max_dphi)
        hint = current_result.mean_contact_force * target / current_result.pressure
        fitted = target <= fine_top
        tol = (s.window_force_tol if fitted else s.carry_force_tol) or None
        handoff = s.lbfgs_handoff_tol or None
        for _attempt in range(7):
            trial = current.copy()
            set_phi(trial, current.phi - dphi)
            trial_result = driver.minimise(trial, hint, force_tol=tol, handoff_tol=handoff)
            # A jammed state that ran out of FIRE steps is kept (counted in the
            # reason): its pressure is far more precise than the fit needs (~1 %).
            if driver.jammed(trial_result):
                break
            dphi *= 0.5
        else:
            break  # the branch ends above the floor; fit what we have
        current, current_result = trial, trial_result
        points.append((current.phi, current_result.pressure))
        driver.report("decompress", current, current_result)
    phi_j, err, _ = _fit(fit_points(s, np.array(points)), alpha)
    return Outcome(phi_j, err, current, current_result, trace=[tuple(p) for p in points])


def fit_points(s: ProtocolSettings, data: np.ndarray) -> np.ndarray:
    """The (phi, p) rows of a decompression trace ``data`` that the fit uses.

    With ``rungs``: the states within half a fine rung of the rungs k <= k_fit (the
    lowest ``fit_decades``); without: p <= floor * 10^fit_decades. At least the last
    three points (a fit of a too narrow window falls back to them).
    """
    floor = s.law_pressure_floor
    if s.rungs:
        margin = 10.0 ** (0.5 / s.steps_per_decade)
        window = floor * 10.0 ** (_window_rungs(s) / s.steps_per_decade) * margin
    else:
        window = floor * 10.0**s.fit_decades * 1.0001
    low = data[data[:, 1] <= window]
    return low if low.shape[0] >= 3 else data[-3:]


def run_protocol(settings: ProtocolSettings, state: State, label: str = "",
                 progress=STDERR, on_bracket=None) -> tuple[Outcome, Driver]:
    """Run ``settings.protocol`` on the random start ``state`` (modified in place).

    ``on_bracket``: passed to ``bisect`` for the bisect protocol (ignored otherwise).
    ``progress``: stream of the progress lines (STDERR: sys.stderr at call time; None:
    none).

    Returns the Outcome and the Driver (which counts force evaluations). Never raises
    for a packing that does not converge: the Outcome then has status
    "not converged", NaN phi_J and the reason.
    """
    driver = Driver(settings, label, progress)
    try:
        set_phi(state, settings.phi_start)
        start = driver.minimise(state, decide=True)
        driver.report("start", state, start, force=True)
        if settings.protocol == "bisect":
            if driver.jammed(start):
                return _jammed_from_start(driver, state, start), driver
            low, high, jammed_state, jammed = bisect(driver, state, start,
                                                     on_bracket=on_bracket)
            outcome = Outcome(0.5 * (low + high), 0.5 * (high - low), jammed_state, jammed)
        elif settings.protocol == "extrapolate":
            branch = None
            if driver.jammed(start):
                prepared, prepared_result = state, start
            elif settings.preparation == "compress":
                _, _, prepared, prepared_result = bisect(driver, state, start, first_jam_only=True)
                # The first jammed state may sit below the fit window: compress it on
                # (small steps, one branch) until the whole window lies below it.
                top = 3.0 * settings.law_pressure_floor * 10.0**settings.fit_decades
                branch = [(prepared.phi, prepared_result.pressure)]
                while prepared_result.pressure < top:
                    set_phi(prepared, prepared.phi + 2e-4)
                    prepared_result = driver.minimise(prepared, decide=True)
                    branch.append((prepared.phi, prepared_result.pressure))
            else:
                prepared = state
                set_phi(prepared, max(settings.quench_phi, state.phi))
                # A looser force_tol (quench_force_tol): the state only starts the
                # branch (N = 2000 mono seed 1: 23.7e3 instead of 25.7e3 evaluations,
                # phi_J unchanged to 1e-7). quench_dt_start: see ProtocolSettings.
                prepared_result = driver.minimise(
                    prepared, force_tol=settings.quench_force_tol or None,
                    dt_start=settings.quench_dt_start or None)
                if not driver.jammed(prepared_result):
                    raise _NotJammed(f"quench to phi={settings.quench_phi} did not jam")
            driver.report("prepared", prepared, prepared_result, force=True)
            outcome = decompress_and_fit(driver, prepared, prepared_result, slope_from=branch)
        elif settings.protocol == "paper_z6":
            outcome = uniaxial_to_z(driver, state, start)
        else:
            from .dynamic import md_outcomes

            outcome = md_outcomes(driver, state)[settings.protocol]
    except BudgetExceeded as exc:
        return Outcome(math.nan, math.nan, state, None, "not converged", str(exc),
                       capped_minimisations=driver.capped_minimisations), driver
    except _NotJammed as exc:
        return Outcome(math.nan, math.nan, state, None, "not converged", str(exc),
                       capped_minimisations=driver.capped_minimisations), driver
    if not math.isfinite(outcome.phi_j):
        outcome.status, outcome.reason = "not converged", "fit failed (too few points)"
        outcome.phi_j = math.nan
    outcome.capped_minimisations = driver.capped_minimisations
    if driver.unconverged:
        outcome.reason = (outcome.reason + "; " if outcome.reason else "") + (
            f"{driver.unconverged} of {driver.minimisations} minimisations hit max_steps"
        )
    return outcome, driver


class _NotJammed(RuntimeError):
    pass


def _jammed_from_start(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
    # Already jammed at phi_start: decompress to unjam first, then bisect upward.
    s = driver.settings
    trial, result = state, start
    while driver.jammed(result):
        trial, result = _trial(driver, trial, trial.phi - s.dphi_start * 5, decide=True)
    low, high, jammed_state, jammed = bisect(driver, trial, result)
    return Outcome(0.5 * (low + high), 0.5 * (high - low), jammed_state, jammed)


def z_all_particles(state: State, h_min: float = 0.0) -> float:
    """Mean contacts per particle over all particles (rattlers included), 2 N_c / N.

    A contact is a pair with h = 1 - r/sigma_ij > ``h_min`` (0: any overlap).
    """
    if h_min <= 0.0:
        i, _ = contacts(state.positions, state.diameters, state.box)
        return 2.0 * i.size / state.n
    from .dynamic import overlaps

    _, _, h = overlaps(state)
    return 2.0 * float(np.count_nonzero(h > h_min)) / state.n


def _crossing(rows: list[tuple[float, float, float]], column: int, target: float):
    """(phi, half step) where column ``column`` of the trace first reaches ``target``."""
    for k in range(1, len(rows)):
        z_prev, z_now = rows[k - 1][column], rows[k][column]
        if z_now >= target:
            phi_prev, phi_now = rows[k - 1][0], rows[k][0]
            frac = (target - z_prev) / (z_now - z_prev) if z_now > z_prev else 1.0
            return phi_prev + frac * (phi_now - phi_prev), 0.5 * (phi_now - phi_prev), k
    return math.nan, math.nan, -1


def uniaxial_to_z(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
    """The paper's rule: compress L_z in strain steps until Z (all particles) >= paper_z_target.

    Both counts are followed, any overlap and h > h_min with h_min the overlap of one
    pair holding the energy ``energy_tol`` (:func:`loosejam.jamming.dynamic.
    contact_threshold`; the scale the minimiser's unjammed tolerance leaves); the
    compression goes on until both reached paper_z_target. ``paper_z6_count`` picks the one
    that gives phi ("any" or "above_h_min"); ``trace`` holds (phi, Z any, Z above
    h_min, pressure) per step, so one run measures the residual-overlap artefact.
    The Outcome's state and result are those of the step where the chosen count crossed.
    """
    from .dynamic import contact_threshold

    s = driver.settings
    h_min = contact_threshold(s.energy_tol, s.law)
    column = 1 if s.paper_z6_count == "any" else 2
    rows = [(state.phi, z_all_particles(state), z_all_particles(state, h_min), start.pressure)]
    result = start
    chosen = None
    while True:
        box = state.box.copy()
        # Coarse steps while unjammed (Z ~ 0 there), quasi-static ones once jammed.
        box[2] *= 1.0 - s.strain_step * (1.0 if driver.jammed(result) else 10.0)
        state.set_box(box)
        result = driver.minimise(state, decide=True)  # quasi-static: fully relaxed
        rows.append((state.phi, z_all_particles(state), z_all_particles(state, h_min),
                     result.pressure))
        driver.report("uniaxial", state, result)
        if chosen is None and rows[-1][column] >= s.paper_z_target:
            chosen = state.copy(), result
        if rows[-1][1] >= s.paper_z_target and rows[-1][2] >= s.paper_z_target:
            break
    phi, err, _ = _crossing(rows, column, s.paper_z_target)
    return Outcome(phi, err, chosen[0], chosen[1], trace=rows)
