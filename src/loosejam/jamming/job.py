"""One jamming job: (R_r, X_s, seed) -> a small dataset of the packing's observables.

This is the unit the pipeline fans out. ``jam_packing`` is the pure-ish core (it
only reads the clock), ``jam_dataset`` turns its result into the netCDF layout of
``loosejam.io`` with length-1 dimensions (Rr, Xs, seed), ``summary_line`` the one
line a finished packing leaves on the terminal. The aggregate
(``loosejam.workflow.aggregate``) places each file on the configured grid by its
coordinates, so that mono-equivalent grid points share one packing and a missing
or unreadable file becomes a NaN point with status "missing".
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..analysis import PackingObservables, packing_observables, species_from_diameters
from ..dem import State
from ..status import STATUS_FLAGS, status_attrs
from ..theory.distributions import size_statistics
from .packing import Composition, check_sizes, composition, initial_state, set_phi
from .protocols import STDERR, Driver, DriverSettings, Outcome, run_protocol, settings_for
from .protocols.paper_md import PaperMDSettings, md_outcomes


@dataclass
class JamResult:
    """Everything one job measured. Units: phi dimensionless, pressure eps/d_l^3."""

    comp: Composition
    seed: int
    settings: DriverSettings
    outcome: Outcome
    observables: PackingObservables | None
    force_evaluations: int
    cpu_seconds: float
    minimisations: int


def _observables(state: State) -> PackingObservables:
    d_max = float(state.diameters.max())
    # Small boxes (N ~ 16) cannot hold the default 1.2 sigma neighbour shell twice.
    factor = min(1.2, 0.999 * float(state.box.min()) / (2.0 * d_max))
    d = state.diameters
    # Polydisperse packings: "small"/"large" rattlers are those below/above the median d.
    species = (species_from_diameters(d) if np.unique(d).size <= 2
               else (d >= np.median(d)).astype(np.int64))
    return packing_observables(
        state.positions, d, state.box, species, neighbour_factor=max(factor, 1.0),
    )


def jam_packing(
    size_ratio: float, x_small: float, seed: int, n_particles: int,
    settings: DriverSettings | None = None, progress=STDERR,
    diameters: np.ndarray | None = None,
) -> JamResult:
    """Generate the packing of (R_r, X_s, seed) and locate phi_J with ``settings``.

    ``settings``: the protocol's settings record (``loosejam.jamming.settings_for``;
    None: the default protocol with the schema's defaults).
    ``diameters`` (N,), e.g. from ``packing.diameters_for`` (any size distribution),
    replaces the two sizes of (R_r, X_s), which then only label the packing.
    ``progress``: stream of the protocol's progress lines (at most one per 2 s;
    STDERR: sys.stderr at call time; None: none).

    Raises ValueError for bad input (before any work); a packing that does not
    converge within its budget comes back with status "not converged" instead.
    """
    settings = settings_for({}) if settings is None else settings
    comp = composition(n_particles, size_ratio, x_small)
    if diameters is not None:
        diameters = check_sizes(diameters)
    state = initial_state(comp, seed, settings.phi_start, diameters)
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
    values.update(out.observables)
    # realised size distribution (scale free): s.d./mean and skewness of the diameters
    _, delta, skew = size_statistics(out.state.diameters)
    values["realised_polydispersity"], values["realised_skewness"] = delta, skew
    dims = ("Rr", "Xs", "seed")
    data = {name: (dims, np.full((1, 1, 1), value)) for name, value in values.items()}
    data["status_reason"] = (dims, np.full((1, 1, 1), out.reason or "", dtype=object))
    coords = {"Rr": [result.comp.size_ratio], "Xs": [result.comp.x_small], "seed": [result.seed]}
    ds = xr.Dataset(data, coords=coords)
    ds["status"] = ds["status"].astype(np.int8)
    ds["status"].attrs.update(status_attrs())
    if save_positions:
        state = out.state
        ds["positions"] = (("particle", "spatial"), state.positions)
        ds["diameters"] = (("particle",), state.diameters)
        ds["box"] = (("spatial",), state.box)
    s = result.settings
    ds.attrs.update({
        "protocol": s.protocol, "law": s.law, "n_particles": result.comp.n_particles,
        "n_large": result.comp.n_large, "minimisations": result.minimisations,
        "settings_json": json.dumps(s.fields_read(), sort_keys=True, default=str),
    })
    return ds


def jam_md_packings(size_ratio: float, x_small: float, seed: int, n_particles: int,
                    settings: PaperMDSettings | None = None, progress=None) -> dict:
    """Both damped-compression packings of (R_r, X_s, seed) from ONE compression.

    Returns {"paper_md_z6": JamResult, "paper_md_knee": JamResult} (see
    :func:`jam_packing`); the two share the compression, so their cpu_seconds and
    force_evaluations are the same (the cost of both). ``settings``: a PaperMDSettings
    (None: the schema's defaults); its protocol is set to each label. Raises
    ValueError for bad input or another protocol's settings.
    """
    settings = PaperMDSettings() if settings is None else settings
    if not isinstance(settings, PaperMDSettings):
        raise ValueError(f"settings: {type(settings).__name__} is not the damped "
                         "compression's PaperMDSettings")
    settings = settings.with_(protocol="paper_md_z6")
    comp = composition(n_particles, size_ratio, x_small)
    state = initial_state(comp, seed, settings.phi_start)
    start = time.process_time()
    label = f" Rr={size_ratio} Xs={x_small} seed={seed}"
    driver = Driver(settings, label, progress)
    set_phi(state, settings.phi_start)
    driver.minimise(state, decide=True)
    outcomes = md_outcomes(driver, state)
    cpu = time.process_time() - start
    return {
        name: JamResult(comp, int(seed), settings.with_(protocol=name), out,
                        _observables(out.state), driver.force_evaluations, cpu,
                        driver.minimisations)
        for name, out in outcomes.items()
    }


def summary_line(result: JamResult) -> str:
    """The one line a finished packing leaves: point, seed, N, status, phi_J, cost.

    ``[jam] Rr=0.8500 Xs=0.1000 seed=3 N=5000: ok phi_J=0.6412345 +- 1.2e-06
    cpu=41.2s evals=1234567 capped=0`` (phi_J dimensionless, CPU seconds of one thread,
    force evaluations, minimisations stopped at max_steps), then the reason for a
    status other than ok or for minimisations that hit max_steps.
    """
    comp, out = result.comp, result.outcome
    line = (f"[jam] Rr={comp.size_ratio:.4f} Xs={comp.x_small:.4f} seed={result.seed} "
            f"N={comp.n_particles}: {out.status} phi_J={out.phi_j:.7f} +- {out.phi_j_err:.1e} "
            f"cpu={result.cpu_seconds:.1f}s evals={result.force_evaluations} "
            f"capped={out.capped_minimisations}")
    return f"{line} ({out.reason})" if out.reason else line
