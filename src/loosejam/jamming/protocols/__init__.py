"""The jamming protocols: each locates the jamming point phi_J of one packing.

Every protocol starts from the same state: uniformly random positions from the seed
at ``phi_start`` (an infinitely fast quench, O'Hern et al. PRE 68, 011306 (2003)),
minimised (:func:`run_protocol`). The protocols, one module each:

* ``extrapolate`` (:mod:`.extrapolate`, the default): prepare a jammed state (quench or
  step compression), decompress it along one branch to a pressure floor and fit
  p^(1/alpha) = a (phi - phi_J).
* ``bisect`` (:mod:`.bisect`): O'Hern bisection between unjammed and jammed states.
* ``paper_z6`` (:mod:`.paper_z6`): the paper's rule, quasi-static: uniaxial strain steps
  with a minimisation each until Z over all particles reaches 6.
* ``paper_md_z6``, ``paper_md_knee`` (:mod:`.paper_md`): the paper's rule as a DEM runs
  it, a damped uniaxial compression stopped at Z = 6 or at the knee of Z(phi); one
  compression gives both.
* ``friction`` (:mod:`.friction`): frictional spheres (``friction_mu``), a damped
  compression with friction, then ``extrapolate``'s pressure ladder and fit with each
  rung relaxed to mechanical stability.

The shared machinery (settings records, the Driver that runs minimisations under a
budget, the registry) is :mod:`.driver`. A new protocol is one module that declares its
settings record and registers itself with one line, plus its import below; the config
schema's ``simulation.protocol`` enum, ``loosejam jam --protocol`` and the protocol
table of docs/jamming.md list the registered ones (a test ties them together).
"""

# Each module registers its protocol(s) on import; the order here is PROTOCOLS' order.
# isort: off
from . import extrapolate, bisect, paper_z6, paper_md, friction  # noqa: F401
# isort: on
from .bisect import BisectSettings
from .driver import (
    DEFAULTS,
    FORCE_EXPONENT,
    STDERR,
    BudgetExceeded,
    Driver,
    DriverSettings,
    NotJammed,
    Outcome,
    ProtocolSpec,
    protocol_knobs,
    protocol_spec,
    register_protocol,
    registered_protocols,
    run_protocol,
    settings_for,
)
from .extrapolate import PREPARATIONS, ExtrapolateSettings
from .friction import FrictionSettings
from .paper_md import MD_PROTOCOLS, PaperMDSettings
from .paper_z6 import PaperZ6Settings

#: the registered protocols' labels, in registration order.
PROTOCOLS = registered_protocols()

__all__ = [
    "DEFAULTS",
    "FORCE_EXPONENT",
    "MD_PROTOCOLS",
    "PREPARATIONS",
    "PROTOCOLS",
    "STDERR",
    "BisectSettings",
    "BudgetExceeded",
    "Driver",
    "DriverSettings",
    "ExtrapolateSettings",
    "FrictionSettings",
    "NotJammed",
    "Outcome",
    "PaperMDSettings",
    "PaperZ6Settings",
    "ProtocolSpec",
    "protocol_knobs",
    "protocol_spec",
    "register_protocol",
    "registered_protocols",
    "run_protocol",
    "settings_for",
]
