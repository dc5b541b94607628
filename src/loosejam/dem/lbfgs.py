"""L-BFGS polish of a nearly relaxed state, the whole loop inside one compiled kernel.

Why a second minimiser: FIRE removes the large rearrangement after a decompression
step quickly, but near the jamming point its last decades of force tolerance are a
slow creep along soft modes, which L-BFGS learns from its last ``memory`` steps (the
measured evaluations: docs/jamming.md, "Internal precision").

Algorithm: Nocedal & Wright, *Numerical Optimization*, 2nd ed., Alg. 7.4 (two-loop
recursion) and 7.5, with H0 = (s.y / y.y) I from the newest pair, and a backtracking
(Armijo) line search (Alg. 3.1; c1 = 1e-4, halving). The first step, and any step
after a reset, is steepest descent scaled so that no particle moves further than
``max_move``; so is every trial step (a cap on the largest particle displacement).
A pair with s.y <= 0 is not stored (the Hessian estimate must stay positive
definite); a direction that is not downhill resets the memory.

Neighbour list: positions move in the cell-sorted frame of the Verlet list; the search
direction lives in the ``v`` work array, which a rebuild permutes with the positions.
A rebuild empties the memory (the stored pairs are in the old order): rebuilds are
rare in a polish, whose displacements are far below the skin.

Round-off: near the floor pressure the energy is ~1e-7 eps and its decrease per step
~1e-17; a step whose energy change is below 1e-13 of the energy cannot be tested by
Armijo, and is accepted when the directional derivative at the trial point is still
not uphill beyond 0.9 |g.d| (the Wolfe curvature side); if neither holds after
``MAX_HALVINGS`` halvings the kernel stops with reason ``line_search``.

Convergence: the same rule as FIRE (:func:`loosejam.dem.common.stop_code`): max_i |F_i| <
force_tol * <|F_ij|> (relative) or < force_tol; or energy per particle < energy_tol.
Units: eps, d_l; m plays no role.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loosejam.dem.common import (
    CONTINUE,
    STOP_FORCE,
    FireOutcome,
    MinimiseResult,
    check_minimiser_args,
    first_pass,
    minimise_result,
    prepare_cache,
    stop_code,
)
from loosejam.dem.forces import NO_UPDATE, forces_of
from loosejam.dem.neighbours import needs_rebuild, rebuild_list, top_two
from loosejam.dem.scene import Scene
from loosejam.dem.state import State

__all__ = ["STOP_LINE_SEARCH", "lbfgs_kernel", "polish"]

#: the line search found no acceptable step (round-off; not converged).
STOP_LINE_SEARCH = 4
#: halvings of a trial step before the line search gives up.
MAX_HALVINGS = 40
_C1 = 1e-4


@njit(cache=True)
def _dot(a, b):
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i, 0] * b[i, 0] + a[i, 1] * b[i, 1] + a[i, 2] * b[i, 2]
    return s


@njit(cache=True)
def _update_dot(a, x, y, z):
    """y <- y + a x, then return z.y (one pass)."""
    s = 0.0
    for i in range(x.shape[0]):
        for c in range(3):
            y[i, c] += a * x[i, c]
            s += z[i, c] * y[i, c]
    return s


@njit(cache=True)
def _direction(f, s_mem, y_mem, rho, yy, n_mem, newest, d, alpha):
    """d <- H f (H the L-BFGS inverse Hessian of the stored pairs; f = -gradient), by
    the two-loop recursion with each axpy and the next dot in one pass (2 n_mem + 1
    passes). Returns (g.d, max_i |d_i|) with g = -f."""
    m = s_mem.shape[0]
    n = f.shape[0]
    d[:, :] = f
    if n_mem > 0:
        dot = rho[newest] * _dot(s_mem[newest], d)
        for j in range(n_mem):  # newest to oldest: d <- d - alpha_k y_k
            k = (newest - j) % m
            alpha[k] = dot
            nxt = (newest - j - 1) % m if j + 1 < n_mem else k
            z = s_mem[nxt] if j + 1 < n_mem else y_mem[(newest - n_mem + 1) % m]
            dot = _update_dot(-alpha[k], y_mem[k], d, z)
            if j + 1 < n_mem:
                dot *= rho[nxt]
        # H0 = gamma I, gamma = s.y / y.y of the newest pair; dot = y_oldest.d here
        gamma = 1.0 / (rho[newest] * yy[newest])
        for i in range(n):
            for c in range(3):
                d[i, c] *= gamma
        dot *= gamma
        for j in range(n_mem - 1, -1, -1):  # oldest to newest: d <- d + (alpha - beta) s
            k = (newest - j) % m
            beta = rho[k] * dot
            z = y_mem[(newest - j + 1) % m] if j > 0 else d
            dot = _update_dot(alpha[k] - beta, s_mem[k], d, z)
    slope = 0.0
    dmax2 = 0.0
    for i in range(n):
        slope -= f[i, 0] * d[i, 0] + f[i, 1] * d[i, 1] + f[i, 2] * d[i, 2]
        dmax2 = max(dmax2, d[i, 0] * d[i, 0] + d[i, 1] * d[i, 1] + d[i, 2] * d[i, 2])
    return slope, np.sqrt(dmax2)


@njit(cache=True)
def _move(x, xref, d, a, f):
    """x <- x + a d and f <- 0 in one pass; returns the squared two largest displacements
    from xref (the rebuild rule's a1 >= a2)."""
    a1 = 0.0
    a2 = 0.0
    for i in range(x.shape[0]):
        u2 = 0.0
        for c in range(3):
            x[i, c] += a * d[i, c]
            f[i, c] = 0.0
            u = x[i, c] - xref[i, c]
            u2 += u * u
        a1, a2 = top_two(u2, a1, a2)
    return a1, a2


@njit(cache=True)
def _pair(t, d, f, s, y):
    """s <- t d, y <- y - f (y held the previous force: y = g - g_old); returns (s.y, y.y)."""
    sy = 0.0
    yy = 0.0
    for i in range(d.shape[0]):
        for c in range(3):
            s[i, c] = t * d[i, c]
            y[i, c] -= f[i, c]
            sy += s[i, c] * y[i, c]
            yy += y[i, c] * y[i, c]
    return sy, yy


@njit(cache=True)
def lbfgs_kernel(nl, v, f, law, effects, stop, memory, max_move, rebuild_first):
    """Run the L-BFGS polish on the cell-sorted record ``nl`` (a
    :class:`~loosejam.dem.neighbours.VerletArrays`); see the module docstring.

    v, f: (N, 3) work arrays (v holds the search direction); ``stop``: a
    :class:`~loosejam.dem.common.FireStop`; ``memory``: pairs kept (>= 1); ``max_move``:
    the largest particle displacement of one trial step (d_l). Returns (nl,
    :class:`~loosejam.dem.common.FireOutcome`); steps counts accepted steps.
    """
    n = nl.x.shape[0]
    nl, disp, n_rebuilds, buf, sums = first_pass(nl, v, f, law, effects, rebuild_first)
    growth = disp.growth  # the diameters do not change in a polish
    n_eval = 1
    s_mem = np.zeros((memory, n, 3))
    y_mem = np.zeros((memory, n, 3))
    rho = np.zeros(memory)
    yy = np.zeros(memory)
    alpha_mem = np.zeros(memory)
    n_mem = 0
    newest = memory - 1
    step = 0
    inv_n = 1.0 / n
    while True:
        reason = stop_code(stop, sums, step, inv_n)
        if reason != CONTINUE:
            break
        slope, vmax = _direction(f, s_mem, y_mem, rho, yy, n_mem, newest, v, alpha_mem)
        if not slope < 0.0:  # not downhill: forget the pairs, go down the force
            n_mem = 0
            slope, vmax = _direction(f, s_mem, y_mem, rho, yy, 0, newest, v, alpha_mem)
        if vmax == 0.0:  # no force at all: nothing to move (force_tol = 0)
            reason = STOP_FORCE
            break
        t = min(1.0 if n_mem > 0 else np.inf, max_move / vmax)
        energy0 = sums.energy
        slot = (newest + 1) % memory
        y_mem[slot] = f  # the pair's y is completed after the step
        rebuilt = False
        moved = 0.0  # the step already applied to x (x = x_before + moved v)
        accepted = False
        for _ in range(MAX_HALVINGS):
            a1, a2 = _move(nl.x, nl.xref, v, t - moved, f)
            moved = t
            if needs_rebuild(a1, a2, growth, nl.skin):
                nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
                rebuilt = True
            sums = forces_of(nl, v, f, law, effects, buf, NO_UPDATE)
            n_eval += 1
            change = sums.energy - energy0
            if change <= _C1 * t * slope:
                accepted = True
                break
            if abs(change) <= 1e-13 * energy0 and -_dot(f, v) <= 0.9 * abs(slope):
                accepted = True
                break
            t *= 0.5
        if not accepted:
            reason = STOP_LINE_SEARCH
            break
        step += 1
        if rebuilt:
            n_mem = 0  # the stored pairs are in the old particle order
            continue
        sy, y2 = _pair(moved, v, f, s_mem[slot], y_mem[slot])
        if sy > 0.0:
            newest = slot
            rho[slot] = 1.0 / sy
            yy[slot] = y2
            n_mem = min(n_mem + 1, memory)
        elif n_mem == memory:
            n_mem -= 1  # the slot held the oldest pair, now overwritten
    return nl, FireOutcome(step, n_eval, n_rebuilds, reason, sums.energy, sums.fsum,
                           sums.ncont, sums.fmax2)


def polish(
    state: State,
    scene: Scene | None = None,
    *,
    max_steps: int = 100_000,
    force_tol: float = 1e-9,
    energy_tol: float = 1e-16,
    relative_force_tol: bool = True,
    memory: int = 5,
    max_move: float = 1e-3,
) -> MinimiseResult:
    """Minimise ``state`` with L-BFGS from where it is; positions are updated in place.

    Meant for a state that FIRE has nearly relaxed (see the module docstring); from a
    far-from-minimum start it is correct but slow (steps capped at ``max_move``, d_l).
    Tolerances as in :func:`loosejam.dem.fire.minimise` (force relative to the mean
    contact force unless ``relative_force_tol`` is False; energy per particle in eps).
    ``memory``: the pairs (s, y) kept; each iteration reads them twice, so its cost
    beside the force pass grows as 4 ``memory`` vector passes (the measured choice of
    5: docs/dem.md, "L-BFGS memory"). The result's reason is "force", "energy",
    "max_steps" or "line_search" (no acceptable step: round-off at a tolerance below
    what float64 resolves). Raises ValueError (naming the argument) for max_steps < 0,
    negative tolerances, memory < 1, max_move <= 0, a box side <= 2 max(d), or (naming
    ``effects``) a frictional scene.
    """
    scene = Scene() if scene is None else scene
    stop = check_minimiser_args(scene, max_steps, force_tol, energy_tol, relative_force_tol,
                                "polish")
    if int(memory) != memory or memory < 1:
        raise ValueError(f"memory must be an integer >= 1, got {memory}")
    if not (np.isfinite(max_move) and max_move > 0.0):
        raise ValueError(f"max_move must be finite and > 0, got {max_move}")
    cache, rebuild_first = prepare_cache(state, scene.skin)
    law = scene.law_record()
    v = np.zeros((state.n, 3))
    f = np.zeros((state.n, 3))
    nl, out = lbfgs_kernel(cache.arrays(), v, f, law, scene.effect_records(minimisation=True),
                           stop, int(memory), float(max_move), rebuild_first)
    return minimise_result(state, cache, nl, out, law,
                           {STOP_LINE_SEARCH: "line_search"})

