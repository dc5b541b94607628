"""The accuracy study's unit of work: one start, one protocol, every precision level.

A *method* of the study (config ``accuracy.methods``) is a protocol plus one precision
knob and its levels, loosest first, the last being the reference:

    {"name": "bisect", "protocol": "bisect", "knob": "bisect_tol",
     "levels": [2e-3, 2e-4, 2e-5], "settings": {}}

``accuracy_runs`` runs that method from one random start (R_r, X_s, seed, N) at every
level and returns phi_J, its error, CPU seconds and force evaluations per level. All
levels start from the same configuration (the seed's first draw), so the difference
to the reference level is the protocol's own error on that start, not sample scatter.

A bisection to a looser tolerance is exactly the tighter one stopped earlier (the
trial sequence does not depend on the tolerance), so ``bisect_tol`` levels come from
one bisection watched at every bracket (``bisect(on_bracket=...)``): same numbers as
separate runs, bit for bit (a test checks it), at the price of the tightest alone.
Every other knob changes the path, so each level is its own run.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from ..status import STATUS_FLAGS
from .packing import composition, initial_state
from .protocols import STDERR, DriverSettings, run_protocol, settings_for

#: knobs whose levels come from one run watched along the way (see module docstring).
PREFIX_KNOBS = {("bisect", "bisect_tol")}


def method_settings(method: Mapping[str, Any], base: Mapping[str, Any]) -> DriverSettings:
    """The settings record of ``method``'s protocol at its reference level, over ``base``.

    ``base``: protocol settings (the simulation's law and protocol_settings); the
    method's own ``settings`` override them, then its protocol and knob. Raises
    ValueError for a knob its protocol does not read or a level the settings reject.
    """
    knob = method["knob"]
    values = {**base, **dict(method.get("settings", {})), "protocol": method["protocol"],
              knob: method["levels"][-1]}
    settings = settings_for(values)
    if knob not in settings.knobs():
        raise ValueError(f"accuracy method {method['name']!r}: protocol "
                         f"{method['protocol']!r} does not read the knob {knob!r} (it reads "
                         f"{sorted(settings.knobs())})")
    return settings


def _record(value: dict[str, np.ndarray], index: int,
            phi_j: float, phi_j_err: float, cpu: float, evals: int, status: str) -> None:
    value["phi_j"][index] = phi_j
    value["phi_j_err"][index] = phi_j_err
    value["cpu_seconds"][index] = cpu
    value["force_evaluations"][index] = evals
    value["status"][index] = STATUS_FLAGS[status]


def accuracy_runs(
    method: Mapping[str, Any], base: Mapping[str, Any], n_particles: int,
    size_ratio: float, x_small: float, seed: int, progress=STDERR,
) -> xr.Dataset:
    """phi_J of one start at every level of ``method``; a Dataset on dimension ``level``.

    Variables (per level): phi_j, phi_j_err (dimensionless), cpu_seconds (one thread,
    process time of the protocol, start minimisation included), force_evaluations,
    status (0 ok, 1 not converged). Attributes: method, knob, protocol, n_particles,
    size_ratio, x_small, seed. Raises ValueError for bad input (before any work); a
    level that does not converge is recorded with its status and NaN phi_J.
    """
    settings = method_settings(method, base)
    # Untimed first: loading (or compiling) the numba kernels would otherwise be
    # charged to the first level, and can cost more than a whole small run.
    warm = composition(16, 0.8, 0.5)
    run_protocol(settings_for({"law": settings.law}), initial_state(warm, 0, 0.55), "", None)
    levels = [float(v) for v in method["levels"]]
    knob = method["knob"]
    comp = composition(n_particles, size_ratio, x_small)
    n_levels = len(levels)
    value = {name: np.full(n_levels, np.nan) for name in
             ("phi_j", "phi_j_err", "cpu_seconds", "force_evaluations")}
    value["status"] = np.full(n_levels, STATUS_FLAGS["not converged"], dtype=np.int8)
    label = f" {method['name']} N={n_particles} Rr={size_ratio} Xs={x_small} seed={seed}"

    if (settings.protocol, knob) in PREFIX_KNOBS:
        if any(b >= a for a, b in itertools.pairwise(levels)):
            raise ValueError(f"accuracy method {method['name']!r}: {knob} levels must "
                             f"decrease (loosest first), got {levels}")
        state = initial_state(comp, seed, settings.phi_start)
        start = time.process_time()
        seen: set[int] = set()

        def on_bracket(phi_low: float, phi_high: float, evals: int) -> None:
            for k, level in enumerate(levels):
                if k not in seen and phi_high - phi_low <= level:
                    seen.add(k)
                    _record(value, k, 0.5 * (phi_low + phi_high),
                            0.5 * (phi_high - phi_low), time.process_time() - start,
                            evals, "ok")

        outcome, driver = run_protocol(settings, state, label, progress, on_bracket=on_bracket)
        if outcome.status != "ok":
            for k in range(n_levels):
                if k not in seen:
                    _record(value, k, math.nan, math.nan,
                            time.process_time() - start, driver.force_evaluations,
                            outcome.status)
        elif len(seen) < n_levels:  # jammed from the start: no bracket was watched
            for k in range(n_levels):
                if k not in seen:
                    _record(value, k, outcome.phi_j, outcome.phi_j_err,
                            time.process_time() - start, driver.force_evaluations, "ok")
    else:
        for k, level in enumerate(levels):
            state = initial_state(comp, seed, settings.phi_start)
            start = time.process_time()
            outcome, driver = run_protocol(settings.with_(**{knob: level}), state,
                                           f"{label} {knob}={level:g}", progress)
            _record(value, k, outcome.phi_j, outcome.phi_j_err,
                    time.process_time() - start, driver.force_evaluations, outcome.status)

    ds = xr.Dataset({name: (("level",), data) for name, data in value.items()},
                    coords={"level": np.arange(n_levels)})
    ds["knob_value"] = (("level",), np.array(levels))
    ds.attrs.update({
        "method": str(method["name"]), "knob": knob, "protocol": settings.protocol,
        "n_particles": int(n_particles), "size_ratio": float(size_ratio),
        "x_small": float(x_small), "seed": int(seed),
    })
    return ds
