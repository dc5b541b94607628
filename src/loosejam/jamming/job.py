"""One jamming job: (R_r, X_s, seed) -> a small dataset of the packing's observables.

This is the unit the pipeline fans out. ``jam_packing`` is the pure-ish core (it
only reads the clock), ``jam_dataset`` turns its result into the netCDF layout of
``loosejam.io`` with length-1 dimensions (Rr, Xs, seed), so that the aggregate is one
``xarray.combine_by_coords``.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import asdict, dataclass

import numpy as np
import xarray as xr

from ..analysis import PackingObservables, packing_observables, species_from_diameters
from ..dem import State
from .packing import Composition, composition, initial_state
from .protocols import Outcome, ProtocolSettings, run_protocol

#: status flags of a packing (netCDF flag_values / flag_meanings).
STATUS_FLAGS = {"ok": 0, "not converged": 1, "failed": 2}


@dataclass
class JamResult:
    """Everything one job measured. Units: phi dimensionless, pressure eps/d_l^3."""

    comp: Composition
    seed: int
    settings: ProtocolSettings
    outcome: Outcome
    observables: PackingObservables | None
    force_evaluations: int
    cpu_seconds: float
    minimisations: int


def _observables(state: State) -> PackingObservables:
    d_max = float(state.diameters.max())
    # Small boxes (N ~ 16) cannot hold the default 1.2 sigma neighbour shell twice.
    factor = min(1.2, 0.999 * float(state.box.min()) / (2.0 * d_max))
    return packing_observables(
        state.positions, state.diameters, state.box,
        species_from_diameters(state.diameters), neighbour_factor=max(factor, 1.0),
    )


def jam_packing(
    size_ratio: float, x_small: float, seed: int, n_particles: int,
    settings: ProtocolSettings | None = None, progress=sys.stderr,
) -> JamResult:
    """Generate the packing of (R_r, X_s, seed) and locate phi_J with ``settings``.

    Raises ValueError for bad input (before any work); a packing that does not
    converge within its budget comes back with status "not converged" instead.
    """
    settings = ProtocolSettings() if settings is None else settings
    comp = composition(n_particles, size_ratio, x_small)
    state = initial_state(comp, seed, settings.phi_start)
    start = time.process_time()
    label = f" Rr={size_ratio} Xs={x_small} seed={seed}"
    outcome, driver = run_protocol(settings, state, label=label, progress=progress)
    observables = _observables(outcome.state)
    return JamResult(
        comp, int(seed), settings, outcome, observables, driver.force_evaluations,
        time.process_time() - start, driver.minimisations,
    )


def jam_dataset(result: JamResult, save_positions: bool = False) -> xr.Dataset:
    """The job's observables as a Dataset with length-1 dims (Rr, Xs, seed)."""
    out, obs = result.outcome, result.observables
    final = out.final
    values = {
        "phi_j": out.phi_j,
        "phi_j_err": out.phi_j_err,
        "phi_final": out.state.phi,
        "pressure": final.pressure if final is not None else math.nan,
        "energy": final.energy if final is not None else math.nan,
        "z_all": obs.z_all,
        "z_backbone": obs.z_backbone,
        "n_backbone": obs.n_backbone,
        "n_rattlers": obs.n_rattlers,
        "n_rattlers_small": obs.n_rattlers_small,
        "n_rattlers_large": obs.n_rattlers_large,
        "isostatic_excess": obs.isostatic_excess,
        "max_overlap": obs.max_overlap,
        "q6": obs.q6,
        "crystal_fraction": obs.crystal_fraction,
        "force_evaluations": result.force_evaluations,
        "capped_minimisations": out.capped_minimisations,
        "cpu_seconds": result.cpu_seconds,
        "n_small": result.comp.n_small,
        "status": STATUS_FLAGS[out.status],
    }
    dims = ("Rr", "Xs", "seed")
    data = {name: (dims, np.full((1, 1, 1), value)) for name, value in values.items()}
    data["status_reason"] = (dims, np.full((1, 1, 1), out.reason or "", dtype=object))
    coords = {"Rr": [result.comp.size_ratio], "Xs": [result.comp.x_small], "seed": [result.seed]}
    ds = xr.Dataset(data, coords=coords)
    ds["status"].attrs.update(
        {"flag_values": np.array(list(STATUS_FLAGS.values()), dtype=np.int8),
         "flag_meanings": " ".join(k.replace(" ", "_") for k in STATUS_FLAGS)}
    )
    ds["status"] = ds["status"].astype(np.int8)
    if save_positions:
        state = out.state
        ds["positions"] = (("particle", "spatial"), state.positions)
        ds["diameters"] = (("particle",), state.diameters)
        ds["box"] = (("spatial",), state.box)
    s = result.settings
    ds.attrs.update({
        "protocol": s.protocol, "law": s.law, "n_particles": result.comp.n_particles,
        "n_large": result.comp.n_large, "minimisations": result.minimisations,
        "settings_json": json.dumps(asdict(s), sort_keys=True, default=str),
    })
    return ds
