"""``bisect``: O'Hern et al. (PRE 68, 011306 (2003)) bisection of phi_J.

Compress the minimised random start in steps of ``dphi_start``; on the first jammed
trial, go back to the last unjammed state and halve the step; always restart from the
last unjammed state; stop when the bracket is narrower than ``bisect_tol``. phi_J is
the midpoint of the last unjammed and jammed fractions, its uncertainty half their
distance. Expensive: its last minimisations sit at phi_J, where FIRE slows down
critically. The loop itself is :func:`loosejam.jamming.protocols.driver.ohern_bisection`
(the ``compress`` preparation of ``extrapolate`` runs it to its first jammed state).
Units: phi dimensionless.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...dem import MinimiseResult, State
from .driver import (
    DEFAULTS,
    Driver,
    DriverSettings,
    Outcome,
    ProtocolSpec,
    ohern_bisection,
    register_protocol,
    trial,
)


@dataclass(frozen=True)
class BisectSettings(DriverSettings):
    """The knobs of ``bisect``: DriverSettings' plus ``dphi_start`` (the first step in
    phi) and ``bisect_tol`` (the bracket width it stops at). Defaults and ranges: the
    config schema. Raises ValueError as DriverSettings."""

    protocol: str = "bisect"
    dphi_start: float = DEFAULTS["dphi_start"]
    bisect_tol: float = DEFAULTS["bisect_tol"]


def _jammed_from_start(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
    # Already jammed at phi_start: decompress to unjam first, then bisect upward.
    s = driver.settings
    moved, result = state, start
    while driver.jammed(result):
        moved, result = trial(driver, moved, moved.phi - s.dphi_start * 5, decide=True)
    low, high, jammed_state, jammed = ohern_bisection(driver, moved, result)
    return Outcome(0.5 * (low + high), 0.5 * (high - low), jammed_state, jammed)


def run(driver: Driver, state: State, start: MinimiseResult) -> Outcome:
    """The protocol: bisect from the minimised start (``driver.on_bracket`` watches)."""
    if driver.jammed(start):
        return _jammed_from_start(driver, state, start)
    low, high, jammed_state, jammed = ohern_bisection(driver, state, start,
                                                      on_bracket=driver.on_bracket)
    return Outcome(0.5 * (low + high), 0.5 * (high - low), jammed_state, jammed)


register_protocol(ProtocolSpec(name="bisect", settings=BisectSettings, run=run))
