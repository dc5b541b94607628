"""Jamming protocols: phi_J, Z, rattlers and order of one (R_r, X_s, seed) packing.

``packing`` (composition, rounding, random start, sizes from any distribution),
``protocols`` (bisect, extrapolate, paper_z6, paper_md_*), ``dynamic`` (the damped
uniaxial compression of paper_md_*), ``job`` (one job -> one dataset). Uses
``analysis``, ``dem`` and ``theory.distributions``.
"""

from ..status import STATUS_FLAGS
from .job import JamResult, jam_dataset, jam_packing, summary_line
from .packing import Composition, check_sizes, composition, diameters_for, initial_state
from .protocols import PREPARATIONS, PROTOCOLS, ProtocolSettings, run_protocol

__all__ = [
    "PREPARATIONS",
    "PROTOCOLS",
    "STATUS_FLAGS",
    "Composition",
    "JamResult",
    "ProtocolSettings",
    "check_sizes",
    "composition",
    "diameters_for",
    "initial_state",
    "jam_dataset",
    "jam_packing",
    "run_protocol",
    "summary_line",
]
