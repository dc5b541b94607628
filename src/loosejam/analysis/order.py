"""Bond orientational order: Steinhardt Q6 and the fraction of crystal-like particles.

A *bond* joins two neighbouring particles; bonds arrive as ``(i, j, rij)`` with i < j
and ``rij`` the minimum-image separation pos_j - pos_i (units d_l, only the direction
matters). Which pairs count as neighbours is the caller's choice (see
``loosejam.analysis.observables``: contact or near-contact bonds).

Definitions (l = 6 by default; Y_lm with the Condon-Shortley phase, orthonormal):

* bond harmonics  Y_lm(r_hat) for every bond, m = -l..l;
* global order    Q_lm = <Y_lm(r_hat)>_bonds,  Q_l = sqrt(4 pi/(2l+1) sum_m |Q_lm|^2)
  (Steinhardt, Nelson and Ronchetti, PRB 28, 784 (1983), Eqs. 1.3-1.4); perfect FCC
  gives Q6 = 0.5745, HCP 0.4848, isotropic random bonds Q6^2 ~ 1/N_bonds;
* local order     q_lm(i) = (1/n_b(i)) sum_{j in nb(i)} Y_lm(r_hat_ij);
* bond coherence  d_l(i, j) = Re sum_m q_lm(i) q_lm(j)* / (|q_l(i)| |q_l(j)|), in [-1, 1];
  a particle is crystal-like when d_6 > 0.7 for at least 7 of its neighbours
  (ten Wolde, Ruiz-Montero and Frenkel, J. Chem. Phys. 104, 9932 (1996)).

For even l, Y_lm(-r_hat) = Y_lm(r_hat), so a bond contributes the same harmonics to
both its ends and the sign convention of ``rij`` does not matter.
"""

from __future__ import annotations

import numpy as np
from scipy import special

from ._checks import as_count, as_pairs, as_separations

CRYSTAL_COHERENCE = 0.7
CRYSTAL_MIN_BONDS = 7


def _ylm(degree: int, m: np.ndarray, polar: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    # scipy >= 1.15 names it sph_harm_y(l, m, polar, azimuth); older scipy has
    # sph_harm(m, l, azimuth, polar) with the same normalisation and phase.
    if hasattr(special, "sph_harm_y"):
        return special.sph_harm_y(degree, m, polar, azimuth)
    return special.sph_harm(m, degree, azimuth, polar)  # pragma: no cover


def bond_harmonics(rij, degree: int = 6) -> np.ndarray:
    """Spherical harmonics Y_lm of each bond direction, shape (M, 2l+1), complex128.

    Column k holds m = k - l. Steinhardt et al., PRB 28, 784 (1983), Eq. 1.1.
    Raises ValueError if ``rij`` is not (M, 3), holds a zero-length bond, or
    ``degree`` < 0.
    """
    degree = as_count(degree, "degree")
    rij = np.asarray(rij, dtype=np.float64)
    if rij.ndim != 2 or rij.shape[1] != 3 or not np.all(np.isfinite(rij)):
        raise ValueError(f"rij must be a finite (M, 3) array, got shape {rij.shape}")
    r = np.sqrt(np.einsum("ij,ij->i", rij, rij))
    if np.any(r == 0.0):
        raise ValueError("rij holds a zero-length bond: its direction is undefined")
    polar = np.arccos(np.clip(rij[:, 2] / np.where(r > 0.0, r, 1.0), -1.0, 1.0))
    azimuth = np.mod(np.arctan2(rij[:, 1], rij[:, 0]), 2.0 * np.pi)
    m = np.arange(-degree, degree + 1)
    return _ylm(degree, m[None, :], polar[:, None], azimuth[:, None])


def _invariant(qlm: np.ndarray, degree: int) -> np.ndarray:
    return np.sqrt(4.0 * np.pi / (2 * degree + 1) * np.sum(np.abs(qlm) ** 2, axis=-1))


def global_bond_order(rij, degree: int = 6) -> float:
    """Global Steinhardt order Q_l of a set of bonds (dimensionless, in [0, 1]).

    Q_lm is averaged over all bonds (each bond once), then made rotationally
    invariant. Steinhardt et al., PRB 28, 784 (1983), Eqs. 1.3-1.4. NaN with no bonds.
    Raises as ``bond_harmonics``.
    """
    ylm = bond_harmonics(rij, degree)
    if ylm.shape[0] == 0:
        return float("nan")
    return float(_invariant(ylm.mean(axis=0), degree))


def local_qlm(i, j, rij, n_particles: int, degree: int = 6) -> np.ndarray:
    """Per-particle q_lm(i), the mean of Y_lm over the bonds of i; shape (N, 2l+1).

    A particle without bonds gets q_lm = 0. Reference: ten Wolde et al., J. Chem.
    Phys. 104, 9932 (1996), Eq. 3. Raises ValueError on bad pairs or ``rij``.
    """
    i, j = as_pairs(i, j, n_particles)
    ylm = bond_harmonics(as_separations(rij, i.size), degree)
    n_bonds = np.bincount(i, minlength=n_particles) + np.bincount(j, minlength=n_particles)
    qlm = np.zeros((n_particles, 2 * degree + 1), dtype=np.complex128)
    np.add.at(qlm, i, ylm)
    np.add.at(qlm, j, ylm if degree % 2 == 0 else -ylm)
    return qlm / np.maximum(n_bonds, 1)[:, None]


def local_bond_order(qlm, degree: int = 6) -> np.ndarray:
    """Per-particle rotational invariant q_l(i) = sqrt(4 pi/(2l+1) sum_m |q_lm(i)|^2)."""
    return _invariant(np.asarray(qlm), degree)


def bond_coherence(qlm, i, j) -> np.ndarray:
    """Normalised coherence d(i, j) = Re q(i).q(j)* / (|q(i)| |q(j)|) for each bond.

    Shape (M,), values in [-1, 1]; 0 where either vector vanishes. ten Wolde et al.,
    J. Chem. Phys. 104, 9932 (1996), Eq. 4. Raises ValueError on bad pairs.
    """
    qlm = np.asarray(qlm)
    if qlm.ndim != 2:
        raise ValueError(f"qlm must have shape (N, 2l+1), got {qlm.shape}")
    i, j = as_pairs(i, j, qlm.shape[0])
    norm = np.sqrt(np.sum(np.abs(qlm) ** 2, axis=1))
    dot = np.real(np.sum(qlm[i] * np.conj(qlm[j]), axis=1))
    denom = norm[i] * norm[j]
    out = np.zeros(i.size)
    np.divide(dot, denom, out=out, where=denom > 0.0)
    return out


def crystal_like(
    i,
    j,
    rij,
    n_particles: int,
    coherence: float = CRYSTAL_COHERENCE,
    min_bonds: int = CRYSTAL_MIN_BONDS,
    degree: int = 6,
) -> np.ndarray:
    """Boolean mask of crystal-like particles (ten Wolde-Frenkel criterion).

    A particle is crystal-like when its bond coherence d_6 exceeds ``coherence``
    (default 0.7) with at least ``min_bonds`` (default 7) of its neighbours.
    ten Wolde et al., J. Chem. Phys. 104, 9932 (1996). Perfect FCC and HCP: all True.
    Raises ValueError on bad pairs, ``rij``, ``coherence`` outside [-1, 1] or
    ``min_bonds`` < 1.
    """
    if not -1.0 <= coherence <= 1.0:
        raise ValueError(f"coherence must lie in [-1, 1], got {coherence!r}")
    min_bonds = as_count(min_bonds, "min_bonds", minimum=1)
    qlm = local_qlm(i, j, rij, n_particles, degree)
    i, j = as_pairs(i, j, n_particles)
    coherent = bond_coherence(qlm, i, j) > coherence
    n_coherent = np.bincount(i[coherent], minlength=n_particles) + np.bincount(
        j[coherent], minlength=n_particles
    )
    return n_coherent >= min_bonds


def crystal_fraction(
    i,
    j,
    rij,
    n_particles: int,
    coherence: float = CRYSTAL_COHERENCE,
    min_bonds: int = CRYSTAL_MIN_BONDS,
    degree: int = 6,
) -> float:
    """Fraction of crystal-like particles (dimensionless, in [0, 1]); see ``crystal_like``.

    NaN for n_particles = 0. Raises as ``crystal_like``.
    """
    mask = crystal_like(i, j, rij, n_particles, coherence, min_bonds, degree)
    if n_particles == 0:
        return float("nan")
    return float(np.count_nonzero(mask) / n_particles)
