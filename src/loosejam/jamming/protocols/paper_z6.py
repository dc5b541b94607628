"""``paper_z6``: the paper's stopping rule, quasi-static.

Uniaxial compression along z in strain steps (``strain_step``, relative change of L_z)
with a minimisation each, until Z over all particles (rattlers included) reaches
``paper_z_target`` = 6; phi is interpolated linearly in Z between the last two steps.
It is offered to measure the rule's bias, not as a definition of phi_J. Units: phi
dimensionless, overlaps h = 1 - r/sigma_ij.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...dem import MinimiseResult, State, contacts
from ..dynamic import contact_threshold, overlaps
from .driver import DEFAULTS, Driver, DriverSettings, Outcome, ProtocolSpec, register_protocol


@dataclass(frozen=True)
class PaperZ6Settings(DriverSettings):
    """The knobs of ``paper_z6``: DriverSettings' plus ``strain_step``,
    ``paper_z_target`` and ``paper_z6_count`` ("any" overlap or "above_h_min", see
    :func:`uniaxial_to_z`). Defaults and ranges: the config schema. Raises ValueError
    as DriverSettings."""

    protocol: str = "paper_z6"
    strain_step: float = DEFAULTS["strain_step"]
    paper_z_target: float = DEFAULTS["paper_z_target"]
    paper_z6_count: str = DEFAULTS["paper_z6_count"]


def z_all_particles(state: State, h_min: float = 0.0) -> float:
    """Mean contacts per particle over all particles (rattlers included), 2 N_c / N.

    A contact is a pair with h = 1 - r/sigma_ij > ``h_min`` (0: any overlap).
    """
    if h_min <= 0.0:
        i, _ = contacts(state.positions, state.diameters, state.box)
        return 2.0 * i.size / state.n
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
    Raises BudgetExceeded past the driver's budget.
    """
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


register_protocol(ProtocolSpec(name="paper_z6", settings=PaperZ6Settings, run=uniaxial_to_z))
