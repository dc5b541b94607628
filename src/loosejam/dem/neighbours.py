"""Neighbours: a uniform cell grid, spatial sorting and a half Verlet list (CSR).

Cell grid. Each box side L_a is cut into n_a = floor(L_a / w_min) cells with
w_min = (largest contact distance) + skin = max(d) + skin, so any pair within its
list cutoff sits in the same or an adjacent cell (27-cell stencil). Where a side has
fewer than 3 cells the stencil along that side collapses to its distinct cells (1 or
2), which is the all-pairs loop along that side; with all sides below 3 cells it is
the plain all-pairs loop. Pairs use the minimum image, so every box side must exceed
twice the largest diameter (checked at the edge).

Spatial sort. At every build the particles are renumbered in cell order (counting
sort, cells x-fastest), so that neighbours are close in memory. The kernels work on
the sorted arrays; ``perm[k]`` is the original index of sorted particle k.

Verlet half list. Row i of the CSR list (``start[i]:start[i+1]`` in ``idx``) holds the
j > i with r_ij < sigma_ij + skin at build time (sigma_ij = (d_i + d_j)/2). Because
rows are processed in increasing i and only hold j > i, the force on i is complete
after row i. For the per-step pass the list is also stored flat (:func:`pair_rows`):
``rows[0, k]`` is the row (i) of pair k and ``rows[1, k]`` the largest j of pairs
0..k, so a pass over blocks of pairs needs no per-row loop (no row-end branch
mispredictions) and knows which particles a block touches.

Rebuild rule (stays correct when diameters or box change). A pair missing from the
list had r >= sigma_b + skin at build. After displacements u_i and a diameter growth
delta_d_i = d_i - d_i(build), r >= r_b - |u_i| - |u_j| >= r_b - (u_(1) + u_(2)), with
u_(1) >= u_(2) the two largest |u| (i != j), and sigma_ij - sigma_b <= max delta_d.
So it can only touch if u_(1) + u_(2) + max(0, max delta_d) >= skin, and the list is
rebuilt when this holds. This is tighter than the textbook 2 max|u| (Allen &
Tildesley, 2nd ed., Sec. 5.3), which matters at large N where the largest
displacement is an outlier. Any box change invalidates the list (the grid and the
minimum image depend on it).

Per-contact state (friction's springs; :mod:`loosejam.dem.effects`). A scene whose
effects keep K doubles per contact has a (K, len(idx)) array aligned with ``idx``
(one row per double: the frictional pass loads and stores it with unit stride).
It is carried through a rebuild by particle ids: :func:`extract_pair_state` lists
the pairs with non-zero state as (original i, original j, values) before the re-sort,
:func:`insert_pair_state` finds each of them in the new list (row min, partner max
of the new sorted indices; negated if the pair now runs the other way) after it.
Pairs are found by minimum image, so a pair whose contact crosses the periodic
boundary, or whose partner was wrapped into the box, keeps its state. A pair with
state is in contact, so it is within the new list's cutoff and is always found.
The same id-keyed form lives on the :class:`~loosejam.dem.State` between runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from loosejam.dem.state import as_box, as_diameters, as_positions, check_box_fits

__all__ = [
    "Displacements",
    "NeighbourCache",
    "VerletArrays",
    "build_list",
    "contacts",
    "displacements_since_build",
    "extract_pair_state",
    "insert_pair_state",
    "must_rebuild",
    "pair_rows",
    "pairs_within",
    "rebuild_list",
    "rebuild_list_carrying",
]


@njit(cache=True)
def wrap_positions(x, box):
    """Wrap positions into [0, L) in place."""
    n = x.shape[0]
    for i in range(n):
        for a in range(3):
            side = box[a]
            y = x[i, a] - side * np.floor(x[i, a] / side)
            # floor can leave y == side for tiny negative x after rounding
            if y >= side:
                y -= side
            x[i, a] = y


@njit(cache=True)
def grid_shape(box, w_min):
    """Cells per side, floor(L / w_min) but at least 1."""
    nx = max(1, int(np.floor(box[0] / w_min)))
    ny = max(1, int(np.floor(box[1] / w_min)))
    nz = max(1, int(np.floor(box[2] / w_min)))
    return nx, ny, nz


@njit(cache=True)
def cell_order(x, box, nx, ny, nz, order, cell_start):
    """Counting sort of wrapped positions by cell; fills order (new -> old) and cell_start."""
    n = x.shape[0]
    ncell = nx * ny * nz
    cid = np.empty(n, dtype=np.int64)
    cell_start[:] = 0
    for i in range(n):
        cx = min(int(x[i, 0] * (nx / box[0])), nx - 1)
        cy = min(int(x[i, 1] * (ny / box[1])), ny - 1)
        cz = min(int(x[i, 2] * (nz / box[2])), nz - 1)
        c = (cz * ny + cy) * nx + cx
        cid[i] = c
        cell_start[c + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    for i in range(n):
        c = cid[i]
        order[fill[c]] = i
        fill[c] += 1


@njit(cache=True)
def _stencil_cells(n):
    """Wrapped neighbour-cell coordinates, (k, n): row a holds (c + off_a) mod n.

    Offsets are (-1, 0, 1) for n >= 3, the distinct (0, 1) for n = 2 and (0,) for
    n = 1 (the all-pairs fallback along that side). Built once per rebuild so that no
    modulo runs inside the pair loops.
    """
    if n >= 3:
        k = 3
    else:
        k = n
    w = np.empty((k, n), dtype=np.int64)
    for c in range(n):
        if n >= 3:
            w[0, c] = (c - 1 + n) % n
            w[1, c] = c
            w[2, c] = (c + 1) % n
        else:
            for a in range(k):
                w[a, c] = (c + a) % n
    return w


@njit(cache=True)
def half_list(x, d, box, nx, ny, nz, cell_start, skin, start, idx):
    """Fill the CSR half list of pairs r < (d_i + d_j)/2 + skin; return the pair count.

    x must be cell-sorted (see ``cell_order``). If idx is too short the count is still
    returned (larger than len(idx)) and the caller reallocates. Per cell, the
    particles of its stencil cells that can pair with it (index above the cell's
    first) are copied to a contiguous candidate buffer: one loop per particle instead
    of 27 short ones.
    """
    n = x.shape[0]
    cap = idx.shape[0]
    lx, ly, lz = box[0], box[1], box[2]
    ilx, ily, ilz = 1.0 / lx, 1.0 / ly, 1.0 / lz
    wx = _stencil_cells(nx)
    wy = _stencil_cells(ny)
    wz = _stencil_cells(nz)
    ncell = nx * ny * nz
    most = 0
    for c in range(ncell):
        most = max(most, cell_start[c + 1] - cell_start[c])
    ncand = wx.shape[0] * wy.shape[0] * wz.shape[0] * most
    cx_ = np.empty(ncand)
    cy_ = np.empty(ncand)
    cz_ = np.empty(ncand)
    cd_ = np.empty(ncand)
    cj_ = np.empty(ncand, dtype=np.int64)
    ok_ = np.empty(ncand, dtype=np.int64)
    m = 0
    for cz in range(nz):
        for cy in range(ny):
            for cx in range(nx):
                c = (cz * ny + cy) * nx + cx
                first = cell_start[c]
                last = cell_start[c + 1]
                if first == last:
                    continue
                nc = 0
                for a in range(wz.shape[0]):
                    for b in range(wy.shape[0]):
                        base = (wz[a, cz] * ny + wy[b, cy]) * nx
                        for e in range(wx.shape[0]):
                            c2 = base + wx[e, cx]
                            for j in range(max(cell_start[c2], first + 1), cell_start[c2 + 1]):
                                cx_[nc] = x[j, 0]
                                cy_[nc] = x[j, 1]
                                cz_[nc] = x[j, 2]
                                cd_[nc] = 0.5 * d[j]
                                cj_[nc] = j
                                nc += 1
                for i in range(first, last):
                    start[i] = m
                    xi, yi, zi, hi = x[i, 0], x[i, 1], x[i, 2], 0.5 * d[i] + skin
                    # SIMD pass over the candidates, then a branch-free append:
                    # acceptance (~15 %) is too unpredictable for a branch.
                    for q in range(nc):
                        dx = cx_[q] - xi
                        dx -= lx * np.rint(dx * ilx)
                        dy = cy_[q] - yi
                        dy -= ly * np.rint(dy * ily)
                        dz = cz_[q] - zi
                        dz -= lz * np.rint(dz * ilz)
                        cut = hi + cd_[q]
                        ok_[q] = (cj_[q] > i) & (dx * dx + dy * dy + dz * dz < cut * cut)
                    for q in range(nc):
                        if m < cap:
                            idx[m] = cj_[q]
                        m += ok_[q]
    start[n] = m
    return m


@njit(cache=True)
def _permute3(a, order, tmp):
    n = order.shape[0]
    for k in range(n):
        o = order[k]
        tmp[k, 0] = a[o, 0]
        tmp[k, 1] = a[o, 1]
        tmp[k, 2] = a[o, 2]
    a[:, :] = tmp


@njit(cache=True)
def rebuild(x, d, v, xref, dref, perm, box, skin, start, idx):
    """Wrap, cell-sort (permuting x, d, v, perm) and rebuild the half list.

    v may have zero rows (no velocities). Sets xref = x and dref = d. Returns the
    (possibly reallocated) idx array. Allocates: this runs rarely, not per step.
    """
    n = x.shape[0]
    wrap_positions(x, box)
    dmax = 0.0
    for i in range(n):
        dmax = max(dmax, d[i])
    nx, ny, nz = grid_shape(box, dmax + skin)
    cell_start = np.empty(nx * ny * nz + 1, dtype=np.int64)
    order = np.empty(n, dtype=np.int64)
    cell_order(x, box, nx, ny, nz, order, cell_start)
    tmp = np.empty((n, 3))
    _permute3(x, order, tmp)
    if v.shape[0] == n:
        _permute3(v, order, tmp)
    dtmp = d.copy()
    ptmp = perm.copy()
    for k in range(n):
        d[k] = dtmp[order[k]]
        perm[k] = ptmp[order[k]]
    m = half_list(x, d, box, nx, ny, nz, cell_start, skin, start, idx)
    if m > idx.shape[0]:
        idx = np.empty(m + m // 4 + 16, dtype=np.uint32)
        half_list(x, d, box, nx, ny, nz, cell_start, skin, start, idx)
    xref[:, :] = x
    dref[:] = d
    return idx


@njit(cache=True)
def pair_rows(start, idx, rows):
    """Fill rows (2, >= m) with the row of each pair and the running max of j; return it.

    rows is reallocated (and returned) when shorter than the list. Indices are
    uint32 (as idx): numba adds no negative-index wraparound to unsigned indexing,
    which takes ~10 % off the gather and scatter loops.
    """
    n = start.shape[0] - 1
    m = start[n]
    if rows.shape[1] < m:
        rows = np.empty((2, idx.shape[0]), dtype=np.uint32)
    jmax = 0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            rows[0, k] = i
            jmax = max(jmax, np.int64(idx[k]))
            rows[1, k] = jmax
    return rows


@njit(cache=True)
def top_two(u2, a1, a2):
    """Update the two largest values (a1 >= a2) with u2."""
    if u2 > a2:
        if u2 > a1:
            return u2, a1
        return a1, u2
    return a1, a2


@njit(cache=True)
def largest_displacements(x, xref):
    """Squares of the two largest |x_i - xref_i| (different particles)."""
    a1 = 0.0
    a2 = 0.0
    for i in range(x.shape[0]):
        dx = x[i, 0] - xref[i, 0]
        dy = x[i, 1] - xref[i, 1]
        dz = x[i, 2] - xref[i, 2]
        a1, a2 = top_two(dx * dx + dy * dy + dz * dz, a1, a2)
    return a1, a2


@njit(cache=True)
def needs_rebuild(a1, a2, grow, skin):
    """The rebuild rule of the module docstring from the squared two largest
    displacements a1 >= a2 (x, xref in the same unwrapped frame) and the growth."""
    return np.sqrt(a1) + np.sqrt(a2) + max(grow, 0.0) >= skin


class VerletArrays(NamedTuple):
    """What every step kernel works on: a :class:`NeighbourCache`'s sorted arrays and
    list, in one record (numba passes it as a struct of the arrays: no copy, no cost).

    x (N, 3), d (N,), xref/dref (at build), perm (sorted -> original), the CSR list
    start (N+1,) / idx (uint32) and its flat form rows (2, len(idx)), box (3,), skin.
    A rebuild may reallocate idx and rows: :func:`rebuild_list` returns a new record.
    """

    x: np.ndarray
    d: np.ndarray
    xref: np.ndarray
    dref: np.ndarray
    perm: np.ndarray
    start: np.ndarray
    idx: np.ndarray
    rows: np.ndarray
    box: np.ndarray
    skin: float


class Displacements(NamedTuple):
    """What the rebuild rule reads: a1 >= a2, the squared two largest displacements
    since the build (d_l^2), and the largest diameter growth since the build (d_l)."""

    a1: float
    a2: float
    growth: float


@njit(cache=True)
def max_growth(d, dref):
    """The largest d_i - dref_i (d_l); 0 for no particles."""
    g = 0.0
    for i in range(d.shape[0]):
        g = max(g, d[i] - dref[i])
    return g


@njit(cache=True)
def displacements_since_build(nl):
    """:class:`Displacements` of the record's x, d against xref, dref."""
    a1, a2 = largest_displacements(nl.x, nl.xref)
    return Displacements(a1, a2, max_growth(nl.d, nl.dref))


@njit(cache=True)
def must_rebuild(disp, skin):
    """The rebuild rule (:func:`needs_rebuild`) on a :class:`Displacements` record."""
    return needs_rebuild(disp.a1, disp.a2, disp.growth, skin)


@njit(cache=True)
def rebuild_list(nl, v, n_rebuilds):
    """Rebuild the Verlet list of ``nl``: the one rebuild step of every kernel.

    Wraps and cell-sorts (permuting x, d, v, perm; v may have zero rows), rebuilds the
    half list and its flat form. Returns (the record with the possibly reallocated idx
    and rows, zero :class:`Displacements`, n_rebuilds + 1).
    """
    idx = rebuild(nl.x, nl.d, v, nl.xref, nl.dref, nl.perm, nl.box, nl.skin, nl.start, nl.idx)
    rows = pair_rows(nl.start, idx, nl.rows)
    nl = VerletArrays(nl.x, nl.d, nl.xref, nl.dref, nl.perm, nl.start, idx, rows, nl.box,
                      nl.skin)
    return nl, Displacements(0.0, 0.0, 0.0), n_rebuilds + 1


@njit(cache=True)
def extract_pair_state(start, idx, perm, state):
    """Pairs with non-zero state: (i, j) original ids (int64) and their columns of
    ``state`` (K, len(idx)) as rows (M, K), in list order; the state is i's against j."""
    n = start.shape[0] - 1
    kk = state.shape[0]
    count = 0
    for k in range(start[n]):
        for c in range(kk):
            if state[c, k] != 0.0:
                count += 1
                break
    ia = np.empty(count, dtype=np.int64)
    ib = np.empty(count, dtype=np.int64)
    vals = np.empty((count, kk))
    q = 0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            keep = False
            for c in range(kk):
                if state[c, k] != 0.0:
                    keep = True
            if keep:
                ia[q] = perm[i]
                ib[q] = perm[idx[k]]
                for c in range(kk):
                    vals[q, c] = state[c, k]
                q += 1
    return ia, ib, vals


@njit(cache=True)
def insert_pair_state(start, idx, perm, ia, ib, vals):
    """A fresh (K, len(idx)) state array for the list (start, idx, perm) holding the
    id-keyed pairs (ia, ib, vals) of :func:`extract_pair_state` (zero elsewhere).

    A pair stored the other way round (its i now the higher sorted index) is negated.
    Pairs not in the list are dropped (they cannot be in contact)."""
    n = start.shape[0] - 1
    kk = vals.shape[1]
    state = np.zeros((kk, idx.shape[0]))
    inv = np.empty(n, dtype=np.int64)
    for k in range(n):
        inv[perm[k]] = k
    for q in range(ia.shape[0]):
        a = inv[ia[q]]
        b = inv[ib[q]]
        sign = 1.0
        if a > b:
            a, b = b, a
            sign = -1.0
        for k in range(start[a], start[a + 1]):
            if np.int64(idx[k]) == b:
                for c in range(kk):
                    state[c, k] = sign * vals[q, c]
                break
    return state


@njit(cache=True)
def rebuild_list_carrying(nl, v, w, state, n_rebuilds):
    """:func:`rebuild_list` that also carries the angular velocities ``w`` (N, 3, permuted
    with the particles) and the per-contact ``state`` (remapped to the new list).

    Returns (record, Displacements, n_rebuilds + 1, the new state array).
    """
    ia, ib, vals = extract_pair_state(nl.start, nl.idx, nl.perm, state)
    old = nl.perm.copy()
    nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
    n = old.shape[0]
    inv = np.empty(n, dtype=np.int64)
    for k in range(n):
        inv[old[k]] = k
    tmp = w.copy()
    for k in range(n):
        src = inv[nl.perm[k]]
        w[k, 0] = tmp[src, 0]
        w[k, 1] = tmp[src, 1]
        w[k, 2] = tmp[src, 2]
    return nl, disp, n_rebuilds, insert_pair_state(nl.start, nl.idx, nl.perm, ia, ib, vals)


def estimate_capacity(n: int, box: np.ndarray, cutoff: float) -> int:
    """Expected half-list length for n particles and the largest pair cutoff (+25 %)."""
    rho = n / float(np.prod(box))
    return int(1.25 * 0.5 * n * rho * 4.0 / 3.0 * np.pi * cutoff**3) + 16


@dataclass(eq=False)
class NeighbourCache:
    """The engine's sorted working copy of a state and its Verlet list.

    Sorted arrays: x (N, 3), d (N,), xref/dref (at build), perm (sorted -> original),
    CSR list start (N+1,) / idx (uint32), its flat form rows (2, len(idx); see
    :func:`pair_rows`); box and skin of the build.
    """

    x: np.ndarray
    d: np.ndarray
    xref: np.ndarray
    dref: np.ndarray
    perm: np.ndarray
    start: np.ndarray
    idx: np.ndarray
    rows: np.ndarray
    box: np.ndarray
    skin: float

    @classmethod
    def empty(cls, positions: np.ndarray, diameters: np.ndarray, box: np.ndarray, skin: float):
        n = positions.shape[0]
        cap = estimate_capacity(n, box, float(np.max(diameters)) + skin)
        return cls(
            x=np.array(positions, dtype=np.float64, order="C"),
            d=np.array(diameters, dtype=np.float64),
            xref=np.array(positions, dtype=np.float64, order="C"),
            dref=np.array(diameters, dtype=np.float64),
            perm=np.arange(n, dtype=np.int64),
            start=np.zeros(n + 1, dtype=np.int64),
            idx=np.empty(cap, dtype=np.uint32),
            rows=np.empty((2, cap), dtype=np.uint32),
            box=box.copy(),
            skin=float(skin),
        )

    def load(self, positions: np.ndarray, diameters: np.ndarray) -> None:
        """Copy a state's arrays into sorted order, unwrapped into the frame of xref.

        Why the unwrapping: a state written back wrapped into [0, L) must not look
        like a displacement of a full box side to the rebuild rule.
        """
        u = positions[self.perm] - self.xref
        u -= self.box * np.rint(u / self.box)
        self.x[:] = self.xref + u
        self.d[:] = diameters[self.perm]

    def arrays(self) -> VerletArrays:
        """The record the step kernels take (the cache's own arrays, not copies)."""
        return VerletArrays(self.x, self.d, self.xref, self.dref, self.perm, self.start,
                            self.idx, self.rows, self.box, float(self.skin))

    def adopt(self, nl: VerletArrays) -> None:
        """Keep the list arrays a kernel returns (a rebuild may have reallocated them)."""
        self.idx, self.rows = nl.idx, nl.rows

    def store(self, positions: np.ndarray) -> None:
        """Write the sorted positions back to a state's array (original order, wrapped)."""
        y = self.x - self.box * np.floor(self.x / self.box)
        positions[self.perm] = np.where(y >= self.box, y - self.box, y)


def build_list(positions, diameters, box, skin: float) -> NeighbourCache:
    """A fresh sorted copy and Verlet list of the given configuration (no validation)."""
    cache = NeighbourCache.empty(positions, diameters, box, skin)
    nl, _, _ = rebuild_list(cache.arrays(), np.empty((0, 3)), 0)
    cache.adopt(nl)
    return cache


def _pairs_from_cache(cache: NeighbourCache) -> tuple[np.ndarray, np.ndarray]:
    n = cache.x.shape[0]
    m = int(cache.start[n])
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(cache.start))
    i = cache.perm[rows]
    j = cache.perm[cache.idx[:m].astype(np.int64)]
    lo = np.minimum(i, j)
    hi = np.maximum(i, j)
    key = np.lexsort((hi, lo))
    return lo[key], hi[key]


def contacts(positions, diameters, box, *, tolerance: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Overlapping pairs: int64 arrays (i, j), i < j, r_ij < sigma_ij (1 + tolerance).

    Units: d_l; sigma_ij = (d_i + d_j)/2, r_ij the minimum-image distance. Pairs are
    sorted by (i, j). ``tolerance`` > 0 counts near-touching pairs (e.g. 1e-9 for an
    exactly touching lattice). Uses the cell list, O(N).
    Raises ValueError (naming the argument) for bad shapes, non-positive diameters or
    box sides, tolerance < 0, or a box side <= 2 max(d).
    """
    x = as_positions(positions)
    d = as_diameters(diameters, x.shape[0])
    b = as_box(box)
    if not np.isfinite(tolerance) or tolerance < 0.0:
        raise ValueError(f"tolerance must be finite and >= 0, got {tolerance}")
    check_box_fits(b, float(np.max(d)) * (1.0 + tolerance) if d.size else 0.0)
    if x.shape[0] < 2:
        return np.empty(0, dtype=np.int64), np.empty(0, dtype=np.int64)
    cache = build_list(x, d * (1.0 + tolerance), b, 0.0)
    return _pairs_from_cache(cache)


def pairs_within(positions, box, cutoff: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All pairs i < j with minimum-image distance r_ij < cutoff, and their separations.

    Returns (i, j, rij): int64 arrays sorted by (i, j) and the (M, 3) float64
    minimum-image vectors rij = x_j - x_i. Units: d_l. Uses the cell list, O(N).
    Raises ValueError (naming the argument) for bad positions or box, or unless
    0 < cutoff <= min(L)/2 (beyond, a pair would have several images within cutoff).
    """
    x = as_positions(positions)
    b = as_box(box)
    if not np.isfinite(cutoff) or cutoff <= 0.0 or cutoff > 0.5 * float(np.min(b)):
        raise ValueError(f"cutoff must be in (0, min(box)/2 = {0.5 * np.min(b):g}], got {cutoff}")
    if x.shape[0] < 2:
        e = np.empty(0, dtype=np.int64)
        return e, e.copy(), np.empty((0, 3))
    cache = build_list(x, np.zeros(x.shape[0]), b, float(cutoff))
    i, j = _pairs_from_cache(cache)
    rij = x[j] - x[i]
    rij -= b * np.rint(rij / b)
    return i, j, rij
