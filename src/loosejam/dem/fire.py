"""FIRE 2.0 energy minimisation, the whole loop inside one compiled kernel.

Algorithm: Guenole et al., Comput. Mater. Sci. 175, 109584 (2020), Algorithm 2
(after Bitzek et al., PRL 97, 170201 (2006)), semi-implicit Euler, as in LAMMPS
``min_style fire``. Per iteration, with P = F.v from the current forces:

* P > 0: after N_delay such steps in a row, dt <- min(f_inc dt, dt_max),
  alpha <- f_alpha alpha;
* P <= 0: (after the first N_delay steps) dt <- f_dec dt unless below dt_min,
  alpha <- alpha_0; half step back x <- x - dt v / 2; v <- 0. Stop after
  ``max_uphill`` such steps in a row;
* kick v <- v + dt F / m, mix v <- (1 - alpha) v + alpha |v| F/|F| (|v| after the
  kick), drift x <- x + dt v.

Displacement cap: the step used for kick and drift is dt_eff = min(dt,
max_displacement / v_bound), with v_bound an upper bound of the largest particle
speed after kick and mixing, computed from reductions already at hand (no extra
pass). This keeps heavy-overlap starts from blowing up.

Fusion: one pass per step. The update (half step back, kick, mixing, drift,
displacement for the rebuild rule, zeroing F) of a particle runs inside the force
pass just before the particle's first pair (:func:`loosejam.dem.forces.force_pass`),
and the FIRE sums F.v, F.F, v.v and max|F_i| are taken as each particle's force
completes. The update must not invalidate the Verlet list used by the same pass, so
it is fused only when the speed bound below proves that the step keeps the rebuild
rule false (:func:`may_fuse`); otherwise (the last steps before a rebuild) a separate
update pass runs first. Both paths do the same arithmetic in the same order, so the
trajectory does not depend on which one ran. The exact rule is re-checked after a
fused pass; were the bound ever wrong, the list is rebuilt and the forces recomputed.

Convergence: max_i |F_i| < force_tol * <|F_ij|> (mean contact force magnitude) with
``relative_force_tol`` (default), else max_i |F_i| < force_tol; or energy per
particle < energy_tol (default 1e-16: the packing is unjammed). m = 1.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loosejam.dem.common import (
    CONTINUE,
    STOP_ENERGY,
    STOP_FORCE,
    STOP_MAX_STEPS,
    STOP_REASONS,
    STOP_UPHILL,
    FireOutcome,
    FireStop,
    MinimiseResult,
    check_minimiser_args,
    first_pass,
    minimise_result,
    prepare_cache,
    stop_code,
)
from loosejam.dem.forces import NO_UPDATE, Update, forces_of, update_range
from loosejam.dem.neighbours import Displacements, must_rebuild, rebuild_list
from loosejam.dem.scene import Scene
from loosejam.dem.state import State

# The stop codes, records and helpers shared with the other kernels live in
# loosejam.dem.common; they are re-exported here for callers of the FIRE module.
__all__ = [
    "STOP_ENERGY",
    "STOP_FORCE",
    "STOP_MAX_STEPS",
    "STOP_REASONS",
    "STOP_UPHILL",
    "FireOutcome",
    "FireStop",
    "MinimiseResult",
    "fire_kernel",
    "minimise",
    "minimise_result",
    "prepare_cache",
]


@njit(cache=True)
def may_fuse(disp, bound, skin):
    """Whether a step that moves no particle further than ``bound`` surely keeps the
    list valid (then the update can run inside the force pass); ``disp`` holds the
    squared two largest displacements a1 >= a2 before the step and the growth. The
    1e-9 margin absorbs round-off in the speed bound; the exact rule is checked after
    the pass anyway."""
    return np.sqrt(disp.a1) + np.sqrt(disp.a2) + 2.0 * bound * (1.0 + 1e-9) + disp.growth < skin


@njit(cache=True)
def fire_kernel(nl, v, f, law, effects, fc, stop, rebuild_first):
    """Run FIRE 2.0 on the cell-sorted record ``nl`` (a
    :class:`~loosejam.dem.neighbours.VerletArrays`); see the module docstring.

    v, f: (N, 3) work arrays in sorted order; ``fc``: ``FireParams.constants()``;
    ``stop``: :class:`FireStop`. Returns (nl, :class:`FireOutcome`); nl's idx and rows
    may be reallocated by a rebuild.
    """
    n = nl.x.shape[0]
    v[:, :] = 0.0
    nl, disp, n_rebuilds, buf, sums = first_pass(nl, v, f, law, effects, rebuild_first)
    n_eval = 1
    dt = fc.dt_start
    alpha = fc.alpha_start
    n_pos = 0
    n_neg = 0
    dt_prev = 0.0
    vmax = 0.0
    step = 0
    inv_n = 1.0 / n
    while True:
        reason = stop_code(stop, sums, step, inv_n)
        if reason != CONTINUE:
            break
        fmax = np.sqrt(sums.fmax2)
        if sums.p_fv > 0.0:
            n_pos += 1
            n_neg = 0
            if n_pos > fc.n_delay:
                dt = min(dt * fc.f_inc, fc.dt_max)
                alpha *= fc.f_alpha
            reset = False
        else:
            n_pos = 0
            n_neg += 1
            if n_neg > fc.max_uphill:
                reason = STOP_UPHILL
                break
            if not (fc.initial_delay and step < fc.n_delay):
                if dt * fc.f_dec >= fc.dt_min:
                    dt *= fc.f_dec
                alpha = fc.alpha_start
            reset = True
        pfv, ff, vv = sums.p_fv, sums.ff, sums.vv
        fnorm = np.sqrt(ff)
        inv_fnorm = 1.0 / fnorm if fnorm > 0.0 else 0.0
        # Speed bound after kick and mixing; both grow with dt, so the bound at the
        # nominal dt also bounds the step at any smaller dt_eff.
        if reset:
            vb = dt * fmax
        else:
            vpost = np.sqrt(max(vv + 2.0 * dt * pfv + dt * dt * ff, 0.0))
            vb = (1.0 - alpha) * (vmax + dt * fmax) + alpha * vpost * fmax * inv_fnorm
        dte = dt
        if vb * dt > fc.max_displacement:
            dte = fc.max_displacement / vb
        if reset:
            vpost = dte * fnorm
        else:
            vpost = np.sqrt(max(vv + 2.0 * dte * pfv + dte * dte * ff, 0.0))
        back = 0.5 * dt_prev if reset else 0.0
        upd = Update(True, back, 0.0 if reset else 1.0, 1.0 - alpha, alpha * vpost * inv_fnorm, dte)
        dt_prev = dte
        step += 1
        if may_fuse(disp, back * vmax + dte * vb, nl.skin):
            # update fused into the force pass (same arithmetic, same order)
            sums = forces_of(nl, v, f, law, effects, buf, upd)
            vmax = np.sqrt(sums.v2max)
            disp = Displacements(sums.a1, sums.a2, disp.growth)
            if must_rebuild(disp, nl.skin):  # only if the bound failed
                nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
                f[:, :] = 0.0
                sums = forces_of(nl, v, f, law, effects, buf, NO_UPDATE)
        else:
            a1, a2, v2max = update_range(0, n, nl.x, v, f, nl.xref, upd, 0.0, 0.0, 0.0)
            vmax = np.sqrt(v2max)
            disp = Displacements(a1, a2, disp.growth)
            if must_rebuild(disp, nl.skin):
                nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
            sums = forces_of(nl, v, f, law, effects, buf, NO_UPDATE)
        n_eval += 1
    return nl, FireOutcome(step, n_eval, n_rebuilds, reason, sums.energy, sums.fsum,
                           sums.ncont, sums.fmax2)


def minimise(
    state: State,
    scene: Scene | None = None,
    *,
    max_steps: int = 100_000,
    force_tol: float = 1e-9,
    energy_tol: float = 1e-16,
    relative_force_tol: bool = True,
) -> MinimiseResult:
    """Minimise the energy of ``state`` with FIRE 2.0; positions are updated in place.

    Units: eps, d_l, t0. ``force_tol`` is relative to the mean contact force magnitude
    unless ``relative_force_tol`` is False (then in eps/d_l); ``energy_tol`` is per
    particle (eps). FIRE velocities and dt are reset at every call (a new packing
    fraction starts from rest). The Verlet list is kept on the state and reused while
    valid. Dynamics-only effects of the scene (damping) are not applied.
    Raises ValueError (naming the argument) for max_steps < 0, negative tolerances,
    a box side <= 2 max(d), or (naming ``effects``) a scene with friction, which has no
    energy to minimise (frictional packings are made with damped dynamics).
    """
    scene = Scene() if scene is None else scene
    stop = check_minimiser_args(scene, max_steps, force_tol, energy_tol, relative_force_tol)
    cache, rebuild_first = prepare_cache(state, scene.skin)
    law = scene.law_record()
    v = np.zeros((state.n, 3))
    f = np.zeros((state.n, 3))
    nl, out = fire_kernel(cache.arrays(), v, f, law, scene.effect_records(minimisation=True),
                          scene.fire.constants(), stop, rebuild_first)
    return minimise_result(state, cache, nl, out, law)
