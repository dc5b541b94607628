"""Pair correlation p(r) of a periodic packing (paper Eq. 14, Figure 2) and its peaks.

Paper Eq. (14) counts, around every particle, the centres at distance in [r, r + b)
and divides by the number density rho = N/V, by N, and by the shell volume:

    p(r) = 1/(rho N) sum_i sum_{j != i} 1[r <= |c_i - c_j| < r + b] / V_shell(r),
    V_shell(r) = (4 pi/3) ((r + b)^3 - r^3),

with the exact shell volume in place of the paper's 4 pi r^2 b (which is biased by
b/r in the first bins). This is the usual radial distribution function g(r): an
ideal gas of N points gives (N - 1)/N, a liquid tends to 1 at large r. Distances use
the minimum image, so r_max must not exceed half the shortest box edge.

Figure 2's data (``pair_correlation_panels``): per panel the p(r) pooled over the
seeds' packings, each scaled to its own large diameter, and the positions of the
contact peak, both sub-peaks of the split second layer (near sqrt(3) and 2) and the
third layer; the workflow writes it to ``results/pair_correlation.nc`` and Figure 2
only draws it.

Pairs arrive as ``(i, j, rij)`` with i < j (each unordered pair once) and all pairs
closer than r_max present; pairs farther than r_max are ignored. Lengths in d_l.
The returned ``r`` are bin centres r + b/2; bin k covers [k b, (k + 1) b).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ._checks import as_box, as_count, as_labels, as_pairs, as_positions, as_separations


def shell_edges(r_max: float, bin_width: float) -> np.ndarray:
    """Bin edges 0, b, 2b, ..., up to the last multiple of b not above r_max (+1e-9 b).

    Raises ValueError if ``bin_width`` <= 0 or ``r_max`` < ``bin_width``.
    """
    if not (np.isfinite(bin_width) and bin_width > 0.0):
        raise ValueError(f"bin_width must be positive and finite, got {bin_width!r}")
    if not (np.isfinite(r_max) and r_max >= bin_width):
        raise ValueError(f"r_max must be finite and >= bin_width={bin_width}, got {r_max!r}")
    n_bins = int(np.floor(r_max / bin_width + 1e-9))
    return bin_width * np.arange(n_bins + 1)


def shell_volumes(edges) -> np.ndarray:
    """Exact spherical shell volumes (4 pi/3)(r_{k+1}^3 - r_k^3) between edges (d_l^3)."""
    edges = np.asarray(edges, dtype=np.float64)
    return 4.0 / 3.0 * np.pi * np.diff(edges**3)


def _check_r_max(r_max: float, box: np.ndarray) -> None:
    if r_max > 0.5 * box.min() * (1.0 + 1e-12):
        raise ValueError(
            f"r_max={r_max} exceeds half the shortest box edge {0.5 * box.min()}: "
            "the minimum image would miss pairs"
        )


def _histogram(rij: np.ndarray, edges: np.ndarray) -> np.ndarray:
    r = np.sqrt(np.einsum("ij,ij->i", rij, rij))
    counts, _ = np.histogram(r, bins=edges)
    return counts


def pair_counts(i, j, rij, n_particles: int, box, r_max: float, bin_width: float):
    """Histogram of unordered pair distances, ``(edges, counts)``; counts are int64.

    The raw material of Eq. (14): sum counts over seeds before normalising when
    averaging packings of different N. Raises as ``pair_correlation``.
    """
    box = as_box(box)
    i, j = as_pairs(i, j, n_particles)
    rij = as_separations(rij, i.size)
    edges = shell_edges(r_max, bin_width)
    _check_r_max(r_max, box)
    return edges, _histogram(rij, edges)


def pair_correlation(i, j, rij, n_particles: int, box, r_max: float, bin_width: float):
    """Radial distribution p(r) of paper Eq. (14), ``(r, g)`` at bin centres.

    g_k = 2 C_k / (N rho V_shell,k), rho = N / V, C_k the unordered pair count in bin k
    (the factor 2 turns it into the paper's ordered double sum). Dimensionless; r in
    d_l. Raises ValueError on bad pairs, ``box``, ``n_particles`` < 1, a
    ``bin_width`` <= 0, or ``r_max`` above half the shortest box edge.
    """
    n_particles = as_count(n_particles, "n_particles", minimum=1)
    edges, counts = pair_counts(i, j, rij, n_particles, box, r_max, bin_width)
    volume = float(np.prod(as_box(box)))
    density = n_particles / volume
    g = 2.0 * counts / (n_particles * density * shell_volumes(edges))
    return 0.5 * (edges[:-1] + edges[1:]), g


def partial_pair_correlation(
    i, j, rij, species, box, r_max: float, bin_width: float, a: int, b: int
):
    """Species-resolved g_ab(r) (``(r, g)``): partners of species b around species a.

    g_ab = V O_ab,k / (N_a N_b V_shell,k), O_ab the ordered count of (a, b) pairs, so
    that g = sum_ab x_a x_b g_ab with x_a = N_a / N (Allen and Tildesley, Computer
    Simulation of Liquids, 2nd ed., Sec. 8.2). ``species``: integer label per particle.
    Raises ValueError as ``pair_correlation``, or if species a or b is absent.
    """
    species_arr = np.asarray(species)
    if species_arr.ndim != 1:
        raise ValueError(f"species must be a 1-D label array, got shape {species_arr.shape}")
    species = as_labels(species_arr, species_arr.shape[0])
    n_particles = species.size
    box_arr = as_box(box)
    i, j = as_pairs(i, j, n_particles)
    rij = as_separations(rij, i.size)
    n_a = int(np.count_nonzero(species == a))
    n_b = int(np.count_nonzero(species == b))
    if n_a == 0 or n_b == 0:
        raise ValueError(f"species a={a} and b={b} must both be present (N_a={n_a}, N_b={n_b})")
    si, sj = species[i], species[j]
    # An unordered pair (p, q) contributes to O_ab once for each orientation that matches.
    weight = ((si == a) & (sj == b)).astype(np.int64) + ((si == b) & (sj == a))
    keep = weight > 0
    edges = shell_edges(r_max, bin_width)
    _check_r_max(r_max, box_arr)
    r = np.sqrt(np.einsum("ij,ij->i", rij[keep], rij[keep]))
    ordered, _ = np.histogram(r, bins=edges, weights=weight[keep])
    g = float(np.prod(box_arr)) * ordered / (n_a * n_b * shell_volumes(edges))
    return 0.5 * (edges[:-1] + edges[1:]), g


def cumulative_coordination(r, g, number_density: float) -> np.ndarray:
    """Running neighbour count n(r_k + b/2) = rho sum_{k' <= k} g_k' V_shell,k'.

    Inverts Eq. (14): the mean number of centres within the upper edge of each bin.
    The count in a shell (r_lo, r_hi) is a difference of two entries. ``r``: uniformly
    spaced bin centres as returned by ``pair_correlation``. Raises ValueError if ``r``
    is not uniform or the shapes differ.
    """
    r = np.asarray(r, dtype=np.float64)
    g = np.asarray(g, dtype=np.float64)
    width = _uniform_width(r)
    if g.shape != r.shape:
        raise ValueError(f"g must have the shape of r {r.shape}, got {g.shape}")
    edges = np.concatenate([r - 0.5 * width, [r[-1] + 0.5 * width]])
    return number_density * np.cumsum(g * shell_volumes(edges))


def _uniform_width(r: np.ndarray) -> float:
    if r.ndim != 1 or r.size < 2:
        raise ValueError(f"r must be a 1-D array of at least 2 bin centres, got shape {r.shape}")
    step = np.diff(r)
    if not (step[0] > 0 and np.allclose(step, step[0], rtol=1e-6, atol=0.0)):
        raise ValueError("r must be uniformly spaced and increasing")
    return float(step[0])


def peak_positions(
    r,
    g,
    n_peaks: int = 3,
    smoothing: float = 0.0,
    min_prominence: float = 0.1,
    r_min: float = 0.0,
) -> np.ndarray:
    """Positions of the first ``n_peaks`` maxima of g(r), refined between bins (d_l).

    Method: optionally smooth g with a Gaussian of standard deviation ``smoothing``
    (units of r; 0 = no smoothing; smoothing broadens the asymmetric contact peak and
    moves it outwards, so keep it below a bin or two there), keep local maxima of
    prominence >= ``min_prominence`` (units of g; rejects shot noise; scipy
    ``find_peaks``) at r >= ``r_min``, and refine each by the vertex of the parabola
    through the maximum bin and its two neighbours, which locates a smooth peak to a
    small fraction of a bin. Returns an array of length ``n_peaks``, ascending,
    padded with NaN when fewer peaks exist (a missing second peak is data, Figure 2d-e).

    Raises ValueError if ``r`` is not uniform, shapes differ, ``n_peaks`` < 1, or
    ``smoothing`` or ``min_prominence`` is negative.
    """
    r = np.asarray(r, dtype=np.float64)
    g = np.asarray(g, dtype=np.float64)
    width = _uniform_width(r)
    if g.shape != r.shape:
        raise ValueError(f"g must have the shape of r {r.shape}, got {g.shape}")
    n_peaks = as_count(n_peaks, "n_peaks", minimum=1)
    if not smoothing >= 0.0:
        raise ValueError(f"smoothing must be >= 0, got {smoothing!r}")
    if not min_prominence >= 0.0:
        raise ValueError(f"min_prominence must be >= 0, got {min_prominence!r}")
    # imported here: scipy.signal costs ~0.5 s to import, and every jam job imports
    # loosejam.analysis without ever finding peaks
    from scipy.ndimage import gaussian_filter1d
    from scipy.signal import find_peaks

    curve = gaussian_filter1d(g, smoothing / width, mode="nearest") if smoothing > 0 else g
    index, _ = find_peaks(curve, prominence=min_prominence)
    index = index[r[index] >= r_min][:n_peaks]
    left, mid, right = curve[index - 1], curve[index], curve[index + 1]
    curvature = left - 2.0 * mid + right
    offset = np.zeros(index.size)
    np.divide(0.5 * (left - right), curvature, out=offset, where=curvature < 0.0)
    out = np.full(n_peaks, np.nan)
    out[: index.size] = r[index] + np.clip(offset, -0.5, 0.5) * width
    return out


def pair_correlation_of_positions(positions, box, r_max: float, bin_width: float, pair_finder=None):
    """p(r) of Eq. (14) straight from positions, ``(r, g)``; pairs from the engine.

    ``pair_finder(positions, box, cutoff) -> (i, j, rij)`` defaults to
    ``loosejam.dem.pairs_within`` (imported here, so that the analysis functions stay
    usable without the engine). Raises as ``pair_correlation``.
    """
    positions = as_positions(positions)
    box_arr = as_box(box)
    _check_r_max(r_max, box_arr)
    if pair_finder is None:
        from loosejam.dem import pairs_within as pair_finder
    i, j, rij = pair_finder(positions, box_arr, r_max)
    return pair_correlation(i, j, rij, positions.shape[0], box_arr, r_max, bin_width)


#: r/d_l windows of the peaks labelled and the smoothing used in each (d_l): the
#: contact peak is a near-delta at sigma_ij (no smoothing); the outer layers are broad
#: and noisy at small N. The second layer is split (jammed packings: sub-peaks at
#: sqrt(3) and 2 sigma), and its two sub-peaks have windows of their own, cut at
#: 1.85 d_l, so that every panel labels the same two features (one window for the
#: whole layer labelled whichever sub-peak happened to be higher). Their smoothing is
#: one default bin (0.02 d_l): the sub-peak at 2 ends in a cliff at 2 sigma, and 0.03
#: d_l flattened it below the prominence cut in a reduced run (N = 256, 2 seeds). In
#: each window the highest maximum is the peak.
SHELLS = ((0.7, 1.3, 0.0), (1.5, 1.85, 0.02), (1.85, 2.25, 0.02), (2.3, 3.05, 0.05))
#: the names of the SHELLS windows (the ``shell`` coordinate of the panels' Dataset).
SHELL_NAMES = ("contact", "second_sqrt3", "second_2", "third")


def seed_averaged_pair_correlation(packings: Sequence[xr.Dataset], r_max: float,
                                   bin_width: float) -> tuple[np.ndarray, np.ndarray]:
    """p(r) of Eq. (14) pooled over packings, ``(r, g)`` with r in units of d_l.

    Each packing is scaled to its own d_l = max(diameters); g is the pair-count
    weighted mean sum_s w_s g_s / sum_s w_s with w_s = N_s^2/V_s (the pooled histogram
    divided by the pooled ideal-gas count). Raises ValueError for no packings or an
    r_max beyond half the shortest scaled box edge.
    """
    if not packings:
        raise ValueError("packings must hold at least one packing dataset")
    total, weight, r = None, 0.0, None
    for ds in packings:
        d_l = float(ds.diameters.max())
        box = ds.box.values / d_l
        r, g = pair_correlation_of_positions(ds.positions.values / d_l, box, r_max, bin_width)
        w = ds.sizes["particle"] ** 2 / float(np.prod(box))
        total = w * g if total is None else total + w * g
        weight += w
    return r, total / weight


def largest_r_max(packings: Sequence[xr.Dataset], r_max: float) -> float:
    """min(r_max, half the shortest box edge in units of d_l over the packings)."""
    half = [0.5 * float(ds.box.min()) / float(ds.diameters.max()) for ds in packings]
    return float(min([r_max, *half]))


def shell_peaks(r, g, shells=SHELLS, min_prominence: float = 0.02) -> np.ndarray:
    """Position of the highest maximum of p(r) in each shell window (d_l), NaN if none.

    Peaks come from :func:`peak_positions` (parabolic refinement) on the part of
    (r, g) inside the window, smoothed as the window says.
    """
    r, g = np.asarray(r, float), np.asarray(g, float)
    out = np.full(len(shells), np.nan)
    for k, (lo, hi, smoothing) in enumerate(shells):
        inside = (r >= lo) & (r <= hi)
        if inside.sum() < 5:
            continue
        found = peak_positions(r[inside], g[inside], n_peaks=20, smoothing=smoothing,
                               min_prominence=min_prominence)
        found = found[np.isfinite(found)]
        if found.size:
            out[k] = found[np.argmax(np.interp(found, r[inside], g[inside]))]
    return out


def pair_correlation_panels(
    panels: Sequence[tuple[float, float]],
    packings: Mapping[tuple[float, float], Sequence[xr.Dataset]],
    r_max: float = 3.2,
    bin_width: float = 0.02,
) -> xr.Dataset:
    """Seed-averaged p(r) and its peaks (``SHELLS``) for each Figure 2 panel.

    ``panels``: (R_r, X_s) of each panel in order; ``packings``: panel -> the packing
    datasets (with ``positions``, ``diameters``, ``box``) of its seeds; a panel without
    packings is NaN. ``r_max`` is lowered to half the shortest box edge (d_l) if
    needed. Returns a Dataset with ``pair_correlation`` (panel, r), ``peak_position``
    (panel, shell),
    ``n_packings`` (panel) and coordinates ``Rr``, ``Xs`` on panel, ``shell`` =
    ``SHELL_NAMES``.
    """
    if not panels:
        raise ValueError("panels must name at least one (R_r, X_s)")
    available = [ds for key in panels for ds in packings.get(tuple(key), ())]
    r_max = largest_r_max(available, r_max) if available else r_max
    r = None
    curves, peaks, counts = [], [], []
    for key in panels:
        group = list(packings.get(tuple(key), ()))
        counts.append(len(group))
        if group:
            r, g = seed_averaged_pair_correlation(group, r_max, bin_width)
            curves.append(g)
            peaks.append(shell_peaks(r, g))
        else:
            curves.append(None)
            peaks.append(np.full(len(SHELLS), np.nan))
    if r is None:
        n_bins = int(np.floor(r_max / bin_width + 1e-9))
        r = bin_width * (np.arange(n_bins) + 0.5)
    curves = [np.full(r.size, np.nan) if c is None else c for c in curves]
    return xr.Dataset(
        {"pair_correlation": (("panel", "r"), np.array(curves)),
         "peak_position": (("panel", "shell"), np.array(peaks)),
         "n_packings": ("panel", np.array(counts))},
        coords={"r": r, "shell": list(SHELL_NAMES),
                "Rr": ("panel", [float(k[0]) for k in panels]),
                "Xs": ("panel", [float(k[1]) for k in panels])},
        attrs={"r_max": r_max, "bin_width": bin_width},
    )
