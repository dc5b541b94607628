"""Small synthetic datasets shaped like phi_rcp.nc, theory.nc and packing files.

Known answers: the mono packings' per-seed phi_J is PHI_MONO + NOISE; the point
(SHIFTED_POINT) is shifted by SHIFT in every seed, so its Delta is SHIFT / PHI_MONO
exactly and a t-test against mono is overwhelming; the other binary points are
shifted by SMALL_SHIFT, well inside their scatter.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from loosejam.analysis import fcc

RR = [0.85, 0.9, 1.0]
XS = [0.0, 0.05, 0.5]
SEEDS = [1, 2, 3, 4, 5]
N_PARTICLES = 1000
PHI_MONO = 0.64
NOISE = np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) * 1e-4
SHIFTED_POINT = (0.9, 0.05)
SHIFT = -1.0e-3
SMALL_SHIFT = 2.0e-5
ATTRS = {"git_commit": "0123456789abcdef+dirty", "source": "loosejam test",
         "config_json": json.dumps({"grid": {"seeds": SEEDS}}, sort_keys=True),
         "n_particles": N_PARTICLES}


def phi_s(rr, xs):
    return xs * rr**3 / (xs * rr**3 + (1.0 - xs))


def phi_rcp_dataset(all_failed: bool = False) -> xr.Dataset:
    """An aggregate-like dataset (same variables and Delta formula as the workflow's)."""
    shape = (len(RR), len(XS), len(SEEDS))
    phi_j = np.empty(shape)
    for a, rr in enumerate(RR):
        for b, xs in enumerate(XS):
            mono = rr == 1.0 or xs in (0.0, 1.0)
            shift = 0.0 if mono else SHIFT if (rr, xs) == SHIFTED_POINT else SMALL_SHIFT
            noise = NOISE if mono else NOISE[::-1] * 1.5
            phi_j[a, b] = PHI_MONO + shift + noise
    status = np.zeros(shape, dtype=np.int8)
    if all_failed:
        phi_j[:] = np.nan
        status[:] = 1
    dims = ("Rr", "Xs", "seed")
    ds = xr.Dataset({"phi_j": (dims, phi_j), "status": (dims, status)},
                    coords={"Rr": RR, "Xs": XS, "seed": SEEDS}, attrs=dict(ATTRS))
    ok = ds.phi_j.where(ds.status == 0)
    ds["n_ok"] = ok.notnull().sum("seed")
    ds["phi_j_mean"] = ok.mean("seed")
    ds["phi_j_sem"] = ok.std("seed", ddof=1) / np.sqrt(ds.n_ok)
    m0, s0 = ds.phi_j_mean.isel(Rr=-1, Xs=0), ds.phi_j_sem.isel(Rr=-1, Xs=0)
    mono = (ds.Rr == 1.0) | (ds.Xs == 0.0) | (ds.Xs == 1.0)
    ds["delta"] = xr.where(mono, 0.0, (ds.phi_j_mean - m0) / m0).where(ds.phi_j_mean.notnull())
    err = np.sqrt(ds.phi_j_sem**2 + (ds.phi_j_mean / m0) ** 2 * s0**2) / m0
    ds["delta_err"] = xr.where(mono, 0.0, err).where(ds.delta.notnull())
    ds["phi_s"] = (("Rr", "Xs"), phi_s(*np.meshgrid(RR, XS, indexing="ij")))
    return ds


def theory_dataset() -> xr.Dataset:
    """A theory.nc-like dataset: a valley at small X_s for 'fitted', none for 'original'."""
    rr = np.linspace(0.5, 1.0, 11)
    xs = np.concatenate([[0.0], np.logspace(-4, 0, 15)])
    r, x = np.meshgrid(rr, xs, indexing="ij")
    bump = (1.0 - r) * x * (1.0 - x)
    original = 0.02 * bump
    fitted = 0.02 * bump * (x - 0.1 * (1.0 - r) / 0.5) / (x + 0.05)
    return xr.Dataset(
        {"delta_fine": (("closure", "Rr_fine", "Xs_fine"), np.stack([original, fitted])),
         "phi_s_fine": (("Rr_fine", "Xs_fine"), phi_s(r, x)),
         "santos_delta_fine": (("Rr_fine", "Xs_fine"), 0.03 * bump),
         "desmond_weeks_delta_fine": (("Rr_fine", "Xs_fine"), 0.04 * bump),
         "n_l": ("closure", [1.0, 0.40]), "n_s": ("closure", [1.0, 0.85])},
        coords={"closure": ["original", "fitted"], "Rr_fine": rr, "Xs_fine": xs},
        attrs=dict(ATTRS),
    )


def packing_dataset(size_ratio: float, x_small: float, seed: int, scale: float = 0.98,
                    jitter: float = 0.02) -> xr.Dataset:
    """A tiny 'packing' file: an FCC crystal (108 spheres) with diameters and lengths
    scaled by ``scale`` (as set_phi does), jittered; nearest neighbours at r/d_l = 1."""
    positions, box = fcc(3, nn_distance=scale)
    rng = np.random.default_rng(seed)
    positions = (positions + jitter * scale * rng.standard_normal(positions.shape)) % box
    diameters = np.full(positions.shape[0], scale)
    return xr.Dataset(
        {"positions": (("particle", "spatial"), positions),
         "diameters": ("particle", diameters), "box": ("spatial", box)},
        coords={"Rr": [size_ratio], "Xs": [x_small], "seed": [seed]},
    )
