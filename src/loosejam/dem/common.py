"""What the step kernels share: cache preparation, the stop test and the result records.

FIRE (:mod:`loosejam.dem.fire`), the L-BFGS polish (:mod:`loosejam.dem.lbfgs`) and the
dynamics (:mod:`loosejam.dem.dynamics`) all start the same way (load the state's
neighbour cache, rebuild if the rule asks, one force pass) and the two minimisers stop
by one rule and report one record:

* :func:`prepare_cache`: the state's sorted working copy and whether to rebuild;
* :func:`first_pass`: the opening rebuild check and force pass of every kernel;
* :func:`stop_code`: the convergence rule, max_i |F_i| < force_tol * <|F_ij|>
  (``relative``) or < force_tol, or energy per particle < energy_tol, or the step
  budget spent; ``STOP_*`` name the outcomes;
* :class:`FireStop`, :class:`FireOutcome` (kernel in/out), :class:`MinimiseResult` and
  :func:`minimise_result` (what ``minimise`` and ``polish`` return).

Units: eps, d_l, t0 = sqrt(m d_l^2 / eps).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from loosejam.dem.effects import spec_of
from loosejam.dem.forces import BUF_PAD, NO_UPDATE, PAIR_BLOCK, evaluate_sorted, forces_of
from loosejam.dem.neighbours import (
    NeighbourCache,
    displacements_since_build,
    must_rebuild,
    rebuild_list,
)
from loosejam.dem.state import State, check_box_fits

__all__ = [
    "CONTINUE",
    "STOP_ENERGY",
    "STOP_FORCE",
    "STOP_MAX_STEPS",
    "STOP_REASONS",
    "STOP_UPHILL",
    "FireOutcome",
    "FireStop",
    "MinimiseResult",
    "check_minimiser_args",
    "first_pass",
    "minimise_result",
    "prepare_cache",
    "stop_code",
]

# Why the kernel stopped (module-level integers: numba folds them into the kernel).
#: not stopped: :func:`stop_code` found no reason.
CONTINUE = -1
#: the step budget ``max_steps`` is spent (not converged).
STOP_MAX_STEPS = 0
#: max |F_i| fell below the force tolerance (converged, jammed or not).
STOP_FORCE = 1
#: the energy per particle fell below ``energy_tol`` (converged: unjammed).
STOP_ENERGY = 2
#: more than ``max_uphill`` consecutive steps with P = F.v <= 0 (not converged).
STOP_UPHILL = 3
#: stop code -> the name ``MinimiseResult.reason`` reports.
STOP_REASONS = {STOP_MAX_STEPS: "max_steps", STOP_FORCE: "force", STOP_ENERGY: "energy",
                STOP_UPHILL: "uphill"}


class FireStop(NamedTuple):
    """When a minimiser kernel stops: after ``max_steps`` iterations, when max |F_i| <
    ``force_tol`` (times the mean contact force if ``relative``), or when the energy
    per particle < ``energy_tol`` (eps)."""

    max_steps: int
    force_tol: float
    relative: bool
    energy_tol: float


class FireOutcome(NamedTuple):
    """What a minimiser kernel returns besides the list: iterations, force evaluations,
    Verlet rebuilds, the stop code (``STOP_*``), and of the last force pass the energy
    (eps), sum of contact force magnitudes, contacts and max |F_i|^2."""

    steps: int
    force_evaluations: int
    n_rebuilds: int
    reason: int
    energy: float
    fsum: float
    ncont: int
    fmax2: float


@njit(cache=True)
def stop_code(stop, sums, step, inv_n):
    """The stop rule on the last force pass's :class:`~loosejam.dem.forces.PassSums`
    after ``step`` iterations: a ``STOP_*`` code, or ``CONTINUE``. The energy test comes
    first (an unjammed state has no contact force to be relative to)."""
    if sums.energy * inv_n < stop.energy_tol:
        return STOP_ENERGY
    if stop.relative:
        threshold = stop.force_tol * sums.fsum / sums.ncont if sums.ncont > 0 else 0.0
    else:
        threshold = stop.force_tol
    if np.sqrt(sums.fmax2) < threshold:
        return STOP_FORCE
    if step >= stop.max_steps:
        return STOP_MAX_STEPS
    return CONTINUE


@njit(cache=True)
def first_pass(nl, v, f, law, effects, rebuild_first):
    """Opening of every kernel: rebuild if asked or if the rule says so, zero f, one
    force pass. Returns (nl, Displacements, n_rebuilds, work buffer, PassSums)."""
    n_rebuilds = 0
    disp = displacements_since_build(nl)
    if rebuild_first or must_rebuild(disp, nl.skin):
        nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
    f[:, :] = 0.0
    buf = np.empty((5, PAIR_BLOCK + BUF_PAD))
    sums = forces_of(nl, v, f, law, effects, buf, NO_UPDATE)
    return nl, disp, n_rebuilds, buf, sums


@dataclass(frozen=True)
class MinimiseResult:
    """Outcome of :func:`loosejam.dem.minimise` (and of the L-BFGS polish).

    energy (eps), energy_per_particle, pressure and stress (3, 3) (eps/d_l^3, positive
    in compression), max_force and mean_contact_force (eps/d_l), n_contacts, steps
    (FIRE iterations), force_evaluations, n_rebuilds (Verlet), converged and reason
    ("force", "energy", "max_steps" or "uphill").
    """

    energy: float
    energy_per_particle: float
    pressure: float
    stress: np.ndarray
    max_force: float
    mean_contact_force: float
    n_contacts: int
    steps: int
    force_evaluations: int
    n_rebuilds: int
    converged: bool
    reason: str


def prepare_cache(state: State, skin: float) -> tuple[NeighbourCache, bool]:
    """The state's neighbour cache loaded with its current arrays, and whether to rebuild.

    A cache is reused when N, skin and box are unchanged; the kernel then applies the
    displacement-and-growth rule. Raises ValueError if a box side <= 2 max(d).
    """
    check_box_fits(state.box, float(np.max(state.diameters)))
    cache = state._neighbours
    if (
        cache is None
        or cache.x.shape[0] != state.n
        or cache.skin != skin
        or not np.array_equal(cache.box, state.box)
    ):
        cache = NeighbourCache.empty(state.positions, state.diameters, state.box, skin)
        return cache, True
    cache.load(state.positions, state.diameters)
    return cache, False


def check_minimiser_args(scene, max_steps, force_tol, energy_tol, relative_force_tol,
                         who: str = "minimise") -> FireStop:
    """Validate a minimiser's arguments and return its :class:`FireStop`.

    Raises ValueError (naming the argument) for max_steps < 0 or negative tolerances,
    and (naming ``effects``) for a scene with an effect that is not conservative
    (friction: no energy to minimise; make frictional packings with damped dynamics).
    """
    if int(max_steps) != max_steps or max_steps < 0:
        raise ValueError(f"max_steps must be an integer >= 0, got {max_steps}")
    for name, val in (("force_tol", force_tol), ("energy_tol", energy_tol)):
        if not np.isfinite(val) or val < 0.0:
            raise ValueError(f"{name} must be finite and >= 0, got {val}")
    for eff in scene.effects:
        spec = spec_of(eff)
        if not (spec.conservative or spec.dynamics_only):
            raise ValueError(
                f"effects: {who} refuses the non-conservative effect {spec.name!r} "
                f"(no energy to minimise; use run_dynamics with damping)"
            )
    return FireStop(int(max_steps), float(force_tol), bool(relative_force_tol),
                    float(energy_tol))


def minimise_result(state: State, cache: NeighbourCache, nl, out: FireOutcome, law,
                    reasons: dict[int, str] | None = None) -> MinimiseResult:
    """Write a minimiser kernel's sorted positions back to ``state`` and evaluate them.

    ``nl``, ``out``: what the kernel returned; ``reasons``: stop codes beyond
    ``STOP_REASONS`` (another kernel's, never converged).
    """
    cache.adopt(nl)
    cache.store(state.positions)
    state._neighbours = cache
    ev = evaluate_sorted(cache, law)
    return MinimiseResult(
        energy=ev.energy,
        energy_per_particle=ev.energy / state.n,
        pressure=ev.pressure,
        stress=ev.stress,
        max_force=float(np.sqrt(out.fmax2)),
        mean_contact_force=float(out.fsum / out.ncont) if out.ncont else 0.0,
        n_contacts=ev.n_contacts,
        steps=int(out.steps),
        force_evaluations=int(out.force_evaluations),
        n_rebuilds=int(out.n_rebuilds),
        converged=out.reason in (STOP_FORCE, STOP_ENERGY),
        reason={**STOP_REASONS, **(reasons or {})}[out.reason],
    )
