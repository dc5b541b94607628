"""Jamming protocols: phi_J, Z, rattlers and order of one (R_r, X_s, seed) packing.

``packing`` (composition, rounding, random start), ``protocols`` (bisect,
extrapolate, paper_z6, paper_md_*), ``dynamic`` (the damped uniaxial compression of
paper_md_*), ``job`` (one job -> one dataset). Uses ``analysis`` and ``dem``.
"""

from .job import STATUS_FLAGS, JamResult, jam_dataset, jam_packing
from .packing import Composition, composition, initial_state
from .protocols import PREPARATIONS, PROTOCOLS, ProtocolSettings, run_protocol

__all__ = [
    "PREPARATIONS",
    "PROTOCOLS",
    "STATUS_FLAGS",
    "Composition",
    "JamResult",
    "ProtocolSettings",
    "composition",
    "initial_state",
    "jam_dataset",
    "jam_packing",
    "run_protocol",
]
