"""Jamming protocols: phi_J, Z, rattlers and order of one (R_r, X_s, seed) packing.

``packing`` (composition, rounding, random start, sizes from any distribution),
``protocols`` (a package: the shared driver and one module per protocol, bisect,
extrapolate, paper_z6, paper_md_*), ``dynamic`` (the damped uniaxial compression of
paper_md_*), ``job`` (one job -> one dataset), ``accuracy`` (one start at every
precision level). Uses ``analysis``, ``dem``, ``theory.distributions`` and the config
schema.
"""

from ..status import STATUS_FLAGS
from .job import JamResult, jam_dataset, jam_md_packings, jam_packing, summary_line
from .packing import Composition, check_sizes, composition, diameters_for, initial_state
from .protocols import (
    PREPARATIONS,
    PROTOCOLS,
    DriverSettings,
    protocol_knobs,
    run_protocol,
    settings_for,
)

__all__ = [
    "PREPARATIONS",
    "PROTOCOLS",
    "STATUS_FLAGS",
    "Composition",
    "DriverSettings",
    "JamResult",
    "check_sizes",
    "composition",
    "diameters_for",
    "initial_state",
    "jam_dataset",
    "jam_md_packings",
    "jam_packing",
    "protocol_knobs",
    "run_protocol",
    "settings_for",
    "summary_line",
]
