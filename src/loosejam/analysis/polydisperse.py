"""Statistics of the polydisperse study: phi_J(delta) per family against the mono packing.

Input: per-packing observables on (family, polydispersity, seed), the delta = 0 row
of every family being the same mono packings (one per seed, shared). Output: per
point the mean phi_J over seeds with status ok, its standard error, and Delta =
(mean - mono mean)/mono mean with two standard errors: ``delta_err`` for independent
samples (as the binary aggregate) and ``delta_err_paired`` from the per-seed
differences phi_J(delta, seed)/phi_J(0, seed) - 1, which is the right one here
because every delta of a seed starts from the same random positions (quantile sizes,
the seed's first draw). ``below_mono_2se`` flags a point whose Delta lies below zero
by more than 2 paired SE: the paper's conjecture of looser polydisperse packings.
The skewness of a diameter set whose s.d./mean is round-off (below
``MONO_POLYDISPERSITY``) is a ratio of round-off terms (it reads -1, 0 or 1 for the
mono packings); it is set to 0, the limit of every family as delta -> 0.

Units: all dimensionless.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

#: status value of a packing that converged (loosejam.jamming.STATUS_FLAGS["ok"]).
STATUS_OK = 0
#: s.d./mean below which a packing's diameters count as one size (round-off only).
MONO_POLYDISPERSITY = 1e-9


def polydisperse_statistics(per_packing: xr.Dataset) -> xr.Dataset:
    """Add the per-point statistics of the module docstring to ``per_packing``.

    Args:
        per_packing: at least ``phi_j``, ``status``, ``realised_polydispersity`` and
            ``realised_skewness`` on (family, polydispersity, seed), with a
            polydispersity 0 (the mono packing) in the coordinate.

    Returns:
        A copy with ``n_ok``, ``phi_j_mean``, ``phi_j_sd``, ``phi_j_sem``,
        ``phi_j_minus_mono``, ``delta``, ``delta_err``, ``delta_err_paired``,
        ``below_mono_2se``, ``realised_polydispersity_mean``, ``realised_skewness_mean``;
        ``realised_skewness`` is 0 where the diameters are one size (module docstring).

    Raises:
        ValueError: no polydispersity 0 in the coordinate.
    """
    deltas = per_packing.polydispersity.values
    if not np.any(deltas == 0.0):
        raise ValueError("polydisperse_statistics: the mono point (polydispersity 0) is needed")
    ds = per_packing.copy()
    ok = ds.phi_j.where(ds.status == STATUS_OK)
    n_ok = ok.notnull().sum("seed")
    ds["n_ok"] = n_ok.astype(np.int32)
    ds["phi_j_mean"] = ok.mean("seed")
    ds["phi_j_sd"] = ok.std("seed", ddof=1).where(n_ok >= 2)
    ds["phi_j_sem"] = ds.phi_j_sd / np.sqrt(n_ok.where(n_ok >= 2))
    mono = ok.sel(polydispersity=0.0)
    mono_mean, mono_sem = ds.phi_j_mean.sel(polydispersity=0.0), ds.phi_j_sem.sel(
        polydispersity=0.0)
    ds["phi_j_minus_mono"] = ds.phi_j_mean - mono_mean
    ds["delta"] = ds.phi_j_mean / mono_mean - 1.0
    independent = np.sqrt(ds.phi_j_sem**2 + (ds.phi_j_mean / mono_mean) ** 2 * mono_sem**2)
    is_mono = ds.polydispersity == 0.0
    ds["delta_err"] = xr.where(is_mono, 0.0, independent / mono_mean).where(ds.delta.notnull())
    ratio = ok / mono - 1.0
    n_pair = ratio.notnull().sum("seed")
    paired = ratio.std("seed", ddof=1) / np.sqrt(n_pair.where(n_pair >= 2))
    ds["delta_err_paired"] = xr.where(is_mono, 0.0, paired).where(ds.delta.notnull())
    ds["below_mono_2se"] = ((ds.delta < -2.0 * ds.delta_err_paired) & ~is_mono).astype(np.int8)
    for name in ("delta_err", "delta_err_paired", "below_mono_2se"):
        ds[name] = ds[name].transpose(*ds.phi_j_mean.dims)
    ds["realised_polydispersity_mean"] = ds.realised_polydispersity.mean("seed")
    one_size = ds.realised_polydispersity < MONO_POLYDISPERSITY
    ds["realised_skewness"] = xr.where(one_size, 0.0, ds.realised_skewness).transpose(
        *ds.realised_skewness.dims).assign_attrs(ds.realised_skewness.attrs)
    ds["realised_skewness_mean"] = ds.realised_skewness.mean("seed")
    return ds
