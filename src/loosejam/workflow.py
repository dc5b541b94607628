"""Entry points the Snakemake scripts call: files and parameters in, files out.

Each function here takes the validated config (or its section) and an output path,
calls the physics in the package, and writes one dataset through ``loosejam.io``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .config import closures_from_config, validate_config
from .io import provenance_attrs, write_dataset
from .theory import fine_axes, theory_dataset


def write_theory(config: Mapping[str, Any], path: str | Path) -> Path:
    """Solve phi_RCP for every configured closure on the coarse and fine grids.

    Writes ``path`` (netCDF4) atomically. Raises ConfigError for an invalid config and
    ValueError for a grid point without a root (naming the point).
    """
    config = validate_config(config)
    theory, grid = config["theory"], config["grid"]
    fine = theory["fine_grid"]
    start = time.perf_counter()
    ds = theory_dataset(
        grid["size_ratio"],
        grid["x_small"],
        closures_from_config(theory),
        z_target=theory["z_target"],
        phi_cp=theory["phi_cp"],
        fine=fine_axes(
            fine["n_size_ratio"], fine["n_x_small"], fine["size_ratio_min"], fine["x_small_min"]
        ),
        rules_phi_mono=theory["rules_phi_mono"],
    )
    ds.attrs.update(provenance_attrs("loosejam theory: phi_RCP of binary spheres", config))
    out = write_dataset(ds, path)
    print(
        f"theory: {ds.sizes['closure']} closures on {ds.sizes['Rr']}x{ds.sizes['Xs']} and "
        f"{ds.sizes['Rr_fine']}x{ds.sizes['Xs_fine']} grids in "
        f"{time.perf_counter() - start:.2f} s -> {out}",
        file=sys.stderr,
    )
    return out
