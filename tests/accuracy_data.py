"""A synthetic accuracy-study dataset with known answers (for analysis and figure tests)."""

from __future__ import annotations

import numpy as np
import xarray as xr

#: true scatter w(N) = A N^-OMEGA of both points, true Delta of point 1.
OMEGA, PREFACTOR, DELTA = 0.5, 0.05, -2.0e-3
PHI_MONO = 0.64
N_VALUES = [500, 1000, 2000, 5000]
SEEDS = [1, 2, 3, 4]


def synthetic_runs() -> xr.Dataset:
    """Runs on (method_name, level, n_particles, point, seed) like aggregate_accuracy's.

    Per seed the offsets are +-w(N) (two seeds each way), so the sample sd is exactly
    w(N) sqrt(4/3) and the mean is exact; level k of each method is off by 10^-(k+3)
    from its last level; CPU seconds grow with N and level.
    """
    methods = ["extrapolate", "bisect"]
    levels = [[1e-4, 1e-5, 1e-6], [2e-3, 2e-4]]
    n_levels = 3
    shape = (2, n_levels, len(N_VALUES), 2, len(SEEDS))
    phi = np.full(shape, np.nan)
    cpu = np.full(shape, np.nan)
    signs = np.array([1.0, -1.0, 1.0, -1.0])
    for m in range(2):
        last = len(levels[m]) - 1
        for k in range(len(levels[m])):
            for a, n in enumerate(N_VALUES):
                w = PREFACTOR * n**-OMEGA
                for p, centre in enumerate((PHI_MONO, PHI_MONO * (1 + DELTA))):
                    offset = 0.0 if k == last else 10.0 ** -(k + 3)
                    phi[m, k, a, p] = centre + w * signs + offset
                    cpu[m, k, a, p] = 1e-2 * n * (k + 1) * (m + 1)
    dims = ("method_name", "level", "n_particles", "point", "seed")
    knob_value = np.full((2, n_levels), np.nan)
    for m in range(2):
        knob_value[m, :len(levels[m])] = levels[m]
    return xr.Dataset(
        {"phi_j": (dims, phi), "phi_j_err": (dims, np.zeros(shape)), "cpu_seconds": (dims, cpu),
         "force_evaluations": (dims, cpu * 1e4),
         "status": (dims, np.where(np.isnan(phi), 3, 0).astype(np.int8)),
         "knob_value": (("method_name", "level"), knob_value),
         "knob": (("method_name",), np.array(["pressure_floor", "bisect_tol"], dtype=object)),
         "point_size_ratio": (("point",), [1.0, 0.9]),
         "point_x_small": (("point",), [0.0, 0.1])},
        coords={"method_name": methods, "level": np.arange(n_levels), "n_particles": N_VALUES,
                "point": [0, 1], "seed": SEEDS},
    )
