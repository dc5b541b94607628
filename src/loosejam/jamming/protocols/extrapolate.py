"""``extrapolate``: prepare a jammed state, decompress it along one branch, fit p -> 0.

After a preparation (``preparation``) the packing is decompressed in steps with a
minimisation each, aiming at fixed pressure rungs (``rungs``) spaced
``steps_per_decade`` per decade over the lowest decade, down to and ending on
``pressure_floor``, and ``coarse_steps_per_decade`` above it (those points only carry
the branch down); phi_J is the zero of the least-squares fit p^(1/alpha) =
a (phi - phi_J) (alpha = 3/2 for Hertz, 1 for harmonic; O'Hern et al., PRE 68, 011306
(2003)) over the points of the lowest ``fit_decades``. No minimisation sits at phi_J,
where FIRE slows down critically.

Preparations: ``quench``: jump from the minimised start straight to ``quench_phi``
(above jamming) and minimise (to ``quench_force_tol``, first time step
``quench_dt_start``); ``compress``: the bisection's own step compression
(``dphi_start``) up to its first jammed state, then on in small steps until the whole
fit window lies below it.

The cost levers (``rungs``, ``coarse_steps_per_decade``, ``quench_force_tol``,
``carry_force_tol``, ``window_force_tol``, ``lbfgs_handoff_tol``,
``quench_dt_start``) and their measured effect on cost and phi_J are in
docs/jamming.md ("Cost: where the work goes and the levers", "Internal precision").
Units: pressure eps/d_l^3 (``pressure_floor`` in Hertz units, see
:attr:`ExtrapolateSettings.law_pressure_floor`); phi dimensionless.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...dem import MinimiseResult, State
from ..packing import set_phi
from .driver import (
    DEFAULTS,
    FORCE_EXPONENT,
    Driver,
    DriverSettings,
    NotJammed,
    Outcome,
    ProtocolSpec,
    ohern_bisection,
    register_protocol,
)

PREPARATIONS = ("quench", "compress")
#: the law whose units ``pressure_floor`` is given in.
_FLOOR_LAW = "hertz"
#: knobs read by one preparation only (the key of a packing leaves out the other's).
_PREPARATION_KNOBS = {"quench": frozenset({"quench_phi", "quench_force_tol",
                                           "quench_dt_start"}),
                      "compress": frozenset({"dphi_start"})}


@dataclass(frozen=True)
class ExtrapolateSettings(DriverSettings):
    """The knobs of ``extrapolate``: DriverSettings' plus the preparation
    (``preparation``, ``quench_phi``, ``quench_force_tol``, ``quench_dt_start`` (t0) for
    quench, ``dphi_start`` for compress), the ladder (``pressure_floor`` (eps/d_l^3,
    Hertz units), ``steps_per_decade``, ``coarse_steps_per_decade``, ``rungs``,
    ``max_dphi``), the fit (``fit_decades``) and the tolerances of the decompression
    steps (``carry_force_tol``, ``window_force_tol``: 0 means force_tol;
    ``lbfgs_handoff_tol``: 0 means FIRE only). Defaults and ranges: the config schema.
    Raises ValueError as DriverSettings.
    """

    protocol: str = "extrapolate"
    preparation: str = DEFAULTS["preparation"]
    quench_phi: float = DEFAULTS["quench_phi"]
    quench_force_tol: float = DEFAULTS["quench_force_tol"]
    quench_dt_start: float = DEFAULTS["quench_dt_start"]
    dphi_start: float = DEFAULTS["dphi_start"]
    pressure_floor: float = DEFAULTS["pressure_floor"]
    steps_per_decade: int = DEFAULTS["steps_per_decade"]
    coarse_steps_per_decade: float = DEFAULTS["coarse_steps_per_decade"]
    rungs: bool = DEFAULTS["rungs"]
    fit_decades: float = DEFAULTS["fit_decades"]
    max_dphi: float = DEFAULTS["max_dphi"]
    carry_force_tol: float = DEFAULTS["carry_force_tol"]
    window_force_tol: float = DEFAULTS["window_force_tol"]
    lbfgs_handoff_tol: float = DEFAULTS["lbfgs_handoff_tol"]

    def unread(self) -> frozenset[str]:
        """DriverSettings' unread knobs, the other preparation's knobs, and
        ``coarse_steps_per_decade`` without ``rungs``."""
        other = [knobs for name, knobs in _PREPARATION_KNOBS.items() if name != self.preparation]
        ladder = () if self.rungs else ("coarse_steps_per_decade",)
        return super().unread().union(*other, ladder)

    @property
    def law_pressure_floor(self) -> float:
        """The floor for this law: ``pressure_floor`` is in Hertz units.

        p ~ h^alpha (``force_exponent``): the floor with the same overlap scale h is
        pressure_floor^(alpha / alpha_Hertz), i.e. pressure_floor^(2/3) for harmonic
        contacts. (A harmonic floor of 3e-7 would ask FIRE for forces below the
        round-off of positions, ~1e-15 d_l times a stiffness of 1.)
        """
        return self.pressure_floor ** (self.force_exponent / FORCE_EXPONENT[_FLOOR_LAW])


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


def _window_rungs(s: ExtrapolateSettings) -> int:
    """Index k_fit of the highest fine rung inside the fit window: floor(spd * fit_decades)."""
    return math.floor(s.steps_per_decade * s.fit_decades + 1e-9)


def _fine_top(s: ExtrapolateSettings) -> float:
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


def _rung_target(s: ExtrapolateSettings, pressure: float) -> float:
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
    the floor. Raises BudgetExceeded past the driver's budget.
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


def fit_points(s: ExtrapolateSettings, data: np.ndarray) -> np.ndarray:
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


def prepare(driver: Driver, state: State, start: MinimiseResult):
    """The jammed state the decompression starts from, by ``preparation``.

    Returns (state, result, branch): ``branch`` the (phi, p) points of the compress
    preparation (the first step's slope), None for the quench. A start that is
    already jammed is used as it is. Raises NotJammed if the quench does not jam,
    BudgetExceeded past the budget.
    """
    s = driver.settings
    if driver.jammed(start):
        return state, start, None
    if s.preparation == "compress":
        _, _, prepared, prepared_result = ohern_bisection(driver, state, start,
                                                          first_jam_only=True)
        # The first jammed state may sit below the fit window: compress it on
        # (small steps, one branch) until the whole window lies below it.
        top = 3.0 * s.law_pressure_floor * 10.0**s.fit_decades
        branch = [(prepared.phi, prepared_result.pressure)]
        while prepared_result.pressure < top:
            set_phi(prepared, prepared.phi + 2e-4)
            prepared_result = driver.minimise(prepared, decide=True)
            branch.append((prepared.phi, prepared_result.pressure))
        return prepared, prepared_result, branch
    set_phi(state, max(s.quench_phi, state.phi))
    # The quench's state only starts the branch, far above the fit window: a looser
    # force tolerance (quench_force_tol) and its own first time step (quench_dt_start)
    # are part of the preparation, like quench_phi.
    result = driver.minimise(state, force_tol=s.quench_force_tol or None,
                             dt_start=s.quench_dt_start or None)
    if not driver.jammed(result):
        raise NotJammed(f"quench to phi={s.quench_phi} did not jam")
    return state, result, None


def run(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
    """The protocol: :func:`prepare`, then :func:`decompress_and_fit`."""
    prepared, prepared_result, branch = prepare(driver, state, start)
    driver.report("prepared", prepared, prepared_result, force=True)
    return decompress_and_fit(driver, prepared, prepared_result, slope_from=branch)


register_protocol(ProtocolSpec(name="extrapolate", settings=ExtrapolateSettings, run=run))
