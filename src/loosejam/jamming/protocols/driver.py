"""The shared driver of the jamming protocols: settings records, minimisations, registry.

A *protocol* locates the jamming point phi_J of one packing. It is a function
``run(driver, state, start) -> Outcome`` that receives the random start already
minimised at ``phi_start`` (:func:`run_protocol` does that part, the same for every
protocol) and a :class:`Driver` that runs its minimisations under one budget of force
evaluations. Each protocol declares its *settings record*: a frozen dataclass, a
subclass of :class:`DriverSettings`, whose fields are exactly the knobs the protocol
reads, with defaults from the config schema (``simulation.protocol_settings`` of
``loosejam/schemas/config.schema.yaml``, their one definition). A protocol joins with
one line in its own module::

    register_protocol(ProtocolSpec(name="bisect", settings=BisectSettings, run=run))

:func:`settings_for` builds the record of a flat mapping (protocol, law, knobs: a
config's ``simulation`` section); :func:`protocol_knobs` gives the resolved knobs that
a packing's archive key hashes.

Also here, because two protocols use it: the O'Hern step compression and bisection
(:func:`ohern_bisection`; ``bisect`` runs it to the end, ``extrapolate``'s ``compress``
preparation to its first jammed state).

A state counts as *unjammed* when FIRE brings its energy per particle below
``energy_tol`` (eps), *jammed* when FIRE converges on forces (max |F_i| < force_tol
<|F_ij|>) with a higher energy (O'Hern et al., PRE 68, 011306 (2003)).
Units: packing fractions dimensionless; pressure in eps/d_l^3; energies in eps.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

from ...config import check_protocol_settings, settings_defaults, settings_schema
from ...dem import MinimiseResult, Scene, State, minimise
from ...dem.lbfgs import polish
from ..packing import set_phi

#: every knob's default, read from the config schema (its one definition).
DEFAULTS = settings_defaults()
#: alpha in p ~ (phi - phi_J)^alpha and F ~ h^alpha of each contact law (O'Hern 2003).
FORCE_EXPONENT = {"hertz": 1.5, "harmonic": 1.0}
#: the fields of a settings record that name the packing's protocol and law, not knobs.
IDENTITY_FIELDS = ("protocol", "law")


@dataclass(frozen=True)
class DriverSettings:
    """The knobs every protocol reads: the law, the start and the minimiser.

    ``protocol`` names the registered protocol the record belongs to (each subclass
    sets its own default). ``law``: contact law. Start: ``phi_start``. Minimiser:
    ``force_tol`` (relative to the mean contact force), ``energy_tol`` (per particle,
    eps), ``max_steps`` per minimisation, ``max_force_evaluations`` in total (the
    budget; past it the packing is "not converged"), ``skin`` (d_l), ``adaptive_dt``,
    ``dt_factor`` (t0), ``fire`` (FIRE parameters). Types, ranges and descriptions are
    the config schema's. Integers given for float fields are stored as floats.

    Raises ValueError naming the field for an out-of-range value, and naming
    ``protocol`` for a protocol this record does not belong to.
    """

    protocol: str = ""
    law: str = DEFAULTS["law"]
    phi_start: float = DEFAULTS["phi_start"]
    force_tol: float = DEFAULTS["force_tol"]
    energy_tol: float = DEFAULTS["energy_tol"]
    max_steps: int = DEFAULTS["max_steps"]
    max_force_evaluations: int = DEFAULTS["max_force_evaluations"]
    skin: float = DEFAULTS["skin"]
    adaptive_dt: bool = DEFAULTS["adaptive_dt"]
    dt_factor: float = DEFAULTS["dt_factor"]
    fire: dict[str, Any] = field(default_factory=lambda: dict(DEFAULTS["fire"]))

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type in ("float", float) and isinstance(value, int) \
                    and not isinstance(value, bool):
                object.__setattr__(self, f.name, float(value))
        # the protocol is checked against the registry, not the schema's enum (which a
        # test keeps equal to the registry): a protocol being added is not there yet
        check_protocol_settings({k: v for k, v in asdict(self).items() if k != "protocol"})
        spec = _REGISTRY.get(self.protocol)
        if spec is None or not isinstance(self, spec.settings):
            owners = [n for n, s in _REGISTRY.items() if isinstance(self, s.settings)]
            raise ValueError(f"protocol={self.protocol!r}: {type(self).__name__} holds the "
                             f"settings of {owners}")

    def with_(self, **changes: Any) -> DriverSettings:
        """A copy with some fields changed (checked as a new record)."""
        return replace(self, **changes)

    def unread(self) -> frozenset[str]:
        """Fields this record holds that its protocol cannot read with these values:
        ``dt_factor`` without ``adaptive_dt`` or with a fixed ``fire`` dt_start (a
        protocol with alternative branches adds the other branches' knobs)."""
        fixed_dt = not self.adaptive_dt or "dt_start" in self.fire
        return frozenset({"dt_factor"} if fixed_dt else ())

    def knobs(self) -> dict[str, Any]:
        """The knobs the protocol reads (name -> value): every field but protocol, law
        and :meth:`unread`. JSON-ready; what a packing's archive key hashes."""
        skip = set(IDENTITY_FIELDS) | self.unread()
        return {name: value for name, value in asdict(self).items() if name not in skip}

    def fields_read(self) -> dict[str, Any]:
        """protocol, law and :meth:`knobs`: what a packing file records (settings_json)."""
        return {"protocol": self.protocol, "law": self.law, **self.knobs()}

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


# --------------------------------------------------------------------------------------
# the registry
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ProtocolSpec:
    """One registered protocol: its label, its settings record (a DriverSettings
    subclass) and ``run(driver, state, start) -> Outcome``, which continues from the
    minimised random start ``state`` (result ``start``) and may raise BudgetExceeded
    or NotJammed (both become a "not converged" Outcome)."""

    name: str
    settings: type[DriverSettings]
    run: Callable[[Driver, State, MinimiseResult], Outcome]


_REGISTRY: dict[str, ProtocolSpec] = {}


def register_protocol(spec: ProtocolSpec) -> ProtocolSpec:
    """Add ``spec`` to the protocols (``loosejam.jamming.PROTOCOLS``, registration order).

    Raises ValueError if the name is taken, the record is not a DriverSettings
    subclass, or one of its fields is not a key of the config schema's settings (its
    default must come from there).
    """
    if spec.name in _REGISTRY:
        raise ValueError(f"protocol {spec.name!r} is already registered")
    if not (isinstance(spec.settings, type) and issubclass(spec.settings, DriverSettings)):
        raise ValueError(f"protocol {spec.name!r}: settings must subclass DriverSettings")
    unknown = sorted({f.name for f in fields(spec.settings)} - set(settings_schema()["properties"]))
    if unknown:
        raise ValueError(f"protocol {spec.name!r}: settings fields {unknown} are not keys of "
                         "simulation.protocol_settings in the config schema")
    _REGISTRY[spec.name] = spec
    return spec


def registered_protocols() -> tuple[str, ...]:
    """The labels of the registered protocols, in registration order."""
    return tuple(_REGISTRY)


def protocol_spec(protocol: str) -> ProtocolSpec:
    """The registered spec of ``protocol``. Raises ValueError naming it otherwise."""
    try:
        return _REGISTRY[protocol]
    except (KeyError, TypeError):
        raise ValueError(f"protocol={protocol!r}: must be one of "
                         f"{list(_REGISTRY)}") from None


def _read_knobs(spec: ProtocolSpec, knobs: Mapping[str, Any]) -> dict[str, Any]:
    # the knobs of ``knobs`` that spec's record holds; the others are checked and dropped
    allowed = set(settings_schema()["properties"]) - set(IDENTITY_FIELDS)
    unknown = sorted(set(knobs) - allowed)
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown protocol setting (allowed: "
                         f"{sorted(allowed)})")
    held = {f.name for f in fields(spec.settings)}
    check_protocol_settings({k: v for k, v in knobs.items() if k not in held})
    return {k: v for k, v in knobs.items() if k in held}


def settings_for(values: Mapping[str, Any]) -> DriverSettings:
    """The settings record of ``values["protocol"]`` (schema default if absent).

    ``values``: ``protocol``, ``law`` and any knobs of ``simulation.protocol_settings``
    (a config's simulation section flattened, ``loosejam.config.settings_values``).
    Knobs the protocol does not read are checked against the schema and dropped; the
    rest fill the record, defaults for what is missing. Raises ValueError naming an
    unknown protocol, an unknown key or an invalid value.
    """
    values = dict(values)
    protocol = values.pop("protocol", DEFAULTS["protocol"])
    law = values.pop("law", DEFAULTS["law"])
    spec = protocol_spec(protocol)
    return spec.settings(protocol=protocol, law=law, **_read_knobs(spec, values))


def protocol_knobs(protocol: str, law: str, settings: Mapping[str, Any]) -> dict[str, Any]:
    """The resolved, JSON-ready knobs ``protocol`` reads, and nothing it does not read.

    ``settings``: knobs of ``simulation.protocol_settings`` (any subset; missing ones
    take the schema's default, ints given for float knobs become floats, knobs the
    protocol does not read are checked and left out). What a packing's archive key
    hashes (``loosejam.archive.packing_simulation``). Raises ValueError naming an
    unknown protocol, an unknown or invalid key.
    """
    spec = protocol_spec(protocol)
    return spec.settings(protocol=protocol, law=law, **_read_knobs(spec, settings)).knobs()


# --------------------------------------------------------------------------------------
# running a protocol
# --------------------------------------------------------------------------------------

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


class NotJammed(RuntimeError):
    """A state the protocol needs jammed is not (the packing is "not converged")."""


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
    #: observables the protocol measures itself (name -> value), written beside the
    #: common ones and replacing those of the same name (friction: the rattler rule)
    observables: dict[str, float] = field(default_factory=dict)


class Driver:
    """Runs minimisations for one protocol and keeps the books (budget, progress).

    ``settings``: the protocol's record; ``label``: text in the progress lines;
    ``progress``: their stream (STDERR, a stream or None); ``on_bracket``: the
    bisection's bracket watcher (see :func:`ohern_bisection`), or None.
    """

    def __init__(self, settings: DriverSettings, label: str = "", progress=STDERR,
                 on_bracket=None):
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
        self.on_bracket = on_bracket
        self.progress = progress_stream(progress)
        self._last_report = -math.inf

    def _scene_for(self, force_hint: float | None) -> Scene:
        # Hertz contacts soften as the overlap h -> 0 (stiffness k = 1.5 sqrt(h) eps/d^2),
        # so a fixed dt that is stable at h ~ 0.1 is ~30x too small near p ~ 1e-6.
        # Scale dt_start (and dt_max = 10 dt_start) with 1/sqrt(k) from the expected
        # mean contact force f ~ h^(3/2). Velocity Verlet is stable below dt ~
        # 2/omega_max ~ 0.54/sqrt(k) (about ten contacts of up to 1.4 k); dt_factor =
        # 0.025 keeps dt_max at half of that (docs/jamming.md, "Cost: where the work
        # goes and the levers", measures other factors).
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
            # every chunk and stall.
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
        if self.progress is None or (not force and now - self._last_report < 2.0):
            return
        self._last_report = now
        print(
            f"[jam{self.label}] {phase:<11} phi={state.phi:.7f} p={result.pressure:.3e} "
            f"E/N={result.energy_per_particle:.2e} steps={result.steps} "
            f"evals={self.force_evaluations}",
            file=self.progress, flush=True,
        )


def trial(
    driver: Driver, state: State, phi: float, force_hint: float | None = None,
    decide: bool = False,
) -> tuple[State, MinimiseResult]:
    """A copy of ``state`` set to ``phi`` (affinely) and minimised through ``driver``."""
    moved = state.copy()
    set_phi(moved, phi)
    return moved, driver.minimise(moved, force_hint, decide=decide)


def ohern_bisection(driver: Driver, state: State, start: MinimiseResult, *,
                    first_jam_only=False, on_bracket=None):
    """O'Hern bisection on phi, restarting from the last unjammed state.

    Compress in steps of ``dphi_start``; on the first jammed trial, go back to the
    last unjammed state and halve the step; stop when the bracket is narrower than
    ``bisect_tol`` (read only without ``first_jam_only``). Returns (phi_low, phi_high,
    jammed_state, jammed_result): the last unjammed and the last jammed fraction
    (``first_jam_only`` stops at the first jammed trial). ``on_bracket``, if given, is
    called as ``on_bracket(phi_low, phi_high, force_evaluations)`` after every trial
    once a bracket exists: a bisection to a looser tolerance is exactly this one
    stopped earlier, so one run measures every tolerance (accuracy study).
    Raises ValueError if ``start`` is already jammed.
    """
    s = driver.settings
    if driver.jammed(start):
        raise ValueError("the start is already jammed: lower phi_start")
    unjammed, phi_low = state, state.phi
    dphi = s.dphi_start
    jammed_state, jammed_result, phi_high = None, None, math.nan
    while True:
        moved, result = trial(driver, unjammed, phi_low + dphi, decide=True)
        if driver.jammed(result):
            jammed_state, jammed_result, phi_high = moved, result, phi_low + dphi
            driver.report("bisect", moved, result)
            if first_jam_only:
                return phi_low, phi_high, jammed_state, jammed_result
        else:
            unjammed, phi_low = moved, phi_low + dphi
            driver.report("compress", moved, result)
        if jammed_state is not None:
            if on_bracket is not None:
                on_bracket(phi_low, phi_high, driver.force_evaluations)
            # Bracket [phi_low, phi_high]: the next trial is its midpoint.
            if phi_high - phi_low <= s.bisect_tol:
                return phi_low, phi_high, jammed_state, jammed_result
            dphi = 0.5 * (phi_high - phi_low)


def run_protocol(settings: DriverSettings, state: State, label: str = "",
                 progress=STDERR, on_bracket=None) -> tuple[Outcome, Driver]:
    """Run ``settings.protocol`` on the random start ``state`` (modified in place).

    The start is set to ``phi_start`` and minimised (FIRE until it converges), then
    the protocol's ``run`` continues. ``on_bracket``: the bisection's bracket watcher
    (:func:`ohern_bisection`; only the ``bisect`` protocol calls it). ``progress``:
    stream of the progress lines (STDERR: sys.stderr at call time; None: none).

    Returns the Outcome and the Driver (which counts force evaluations). Never raises
    for a packing that does not converge: the Outcome then has status
    "not converged", NaN phi_J and the reason. Raises ValueError for an unregistered
    protocol.
    """
    spec = protocol_spec(settings.protocol)
    driver = Driver(settings, label, progress, on_bracket)
    try:
        set_phi(state, settings.phi_start)
        start = driver.minimise(state, decide=True)
        driver.report("start", state, start, force=True)
        outcome = spec.run(driver, state, start)
    except (BudgetExceeded, NotJammed) as exc:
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
