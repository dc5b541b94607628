"""Protocols as registered styles: the registry, the settings records, the archive's knobs.

A protocol reads exactly the knobs its settings record declares (watched attribute by
attribute on small packings), the archive key hashes exactly those
(``protocol_knobs``), and the schema, the CLI and docs/jamming.md list the registry.
"""

import json
import math
import re
import sys
from dataclasses import dataclass, fields
from pathlib import Path

import pytest

from loosejam import archive
from loosejam.__main__ import build_parser
from loosejam.jamming import (
    PROTOCOLS,
    composition,
    initial_state,
    jam_md_packings,
    protocol_knobs,
    run_protocol,
    settings_for,
)
from loosejam.jamming.packing import set_phi
from loosejam.jamming.protocols import (
    DEFAULTS,
    MD_PROTOCOLS,
    BisectSettings,
    DriverSettings,
    Outcome,
    PaperMDSettings,
    ProtocolSpec,
    register_protocol,
)
from loosejam.jamming.protocols import driver as driver_module
from loosejam.workflow.job import MD_OUTPUTS, packing_spec, simulation_knobs

ROOT = Path(__file__).resolve().parents[2]
#: a damped compression that jams quickly (tests/jamming/test_dynamic.py's FAST)
MD_FAST = {"max_force_evaluations": 3_000_000, "md_strain_rate": 1e-4, "md_probe_every": 4}
#: the record's own methods, which touch every field without the protocol reading it
_BOOKKEEPING = {"__post_init__", "with_", "knobs", "fields_read", "unread", "__eq__",
                "__repr__"}


def test_registry_order_is_the_protocol_list():
    assert PROTOCOLS == ("extrapolate", "bisect", "paper_z6", "paper_md_z6", "paper_md_knee",
                         "friction")
    assert driver_module.registered_protocols() == PROTOCOLS


def test_protocol_knobs_fills_defaults_and_leaves_out_what_the_protocol_never_reads():
    bisect = protocol_knobs("bisect", "hertz", {})
    assert bisect["bisect_tol"] == DEFAULTS["bisect_tol"]
    assert bisect["fire"] == {} and bisect["max_steps"] == DEFAULTS["max_steps"]
    assert "pressure_floor" not in bisect and "protocol" not in bisect and "law" not in bisect
    assert not any(k.startswith("md_") for k in bisect)
    quench = protocol_knobs("extrapolate", "hertz", {"md_strain_rate": 1e-3})
    assert "md_strain_rate" not in quench and "bisect_tol" not in quench
    # the preparation's branch decides: the quench reads no compression step, and back
    assert "quench_phi" in quench and "dphi_start" not in quench
    compress = protocol_knobs("extrapolate", "hertz", {"preparation": "compress"})
    assert "dphi_start" in compress and "quench_phi" not in compress
    z6 = protocol_knobs("paper_z6", "hertz", {})
    assert {"strain_step", "paper_z_target", "paper_z6_count"} <= set(z6)
    assert "quench_phi" not in z6 and "dphi_start" not in z6
    assert protocol_knobs("paper_md_z6", "hertz", {}) == protocol_knobs("paper_md_knee",
                                                                         "hertz", {})
    # a fixed FIRE time step is never scaled: dt_factor is then not read
    assert "dt_factor" not in protocol_knobs("bisect", "hertz", {"adaptive_dt": False})
    assert "dt_factor" not in protocol_knobs("bisect", "hertz", {"fire": {"dt_start": 0.05}})


def test_protocol_knobs_is_json_ready_and_spelling_free():
    spelled = protocol_knobs("extrapolate", "harmonic", {"pressure_floor": 5.0e-7,
                                                         "fit_decades": 1, "quench_phi": 0.68})
    assert spelled == protocol_knobs("extrapolate", "harmonic", {})
    assert type(spelled["fit_decades"]) is float and type(spelled["steps_per_decade"]) is int
    assert json.loads(json.dumps(spelled)) == spelled


@pytest.mark.parametrize(("protocol", "settings", "named"), [
    ("extrapolate", {"pressure_flor": 1e-6}, "pressure_flor"),
    ("bisect", {"pressure_floor": -1.0}, "pressure_floor"),  # checked though not read
    ("bisect", {"bisect_tol": "tight"}, "bisect_tol"),
    ("paper_z6", {"paper_z6_count": "some"}, "paper_z6_count"),
    ("anneal", {}, "protocol"),
    ("bisect", {"protocol": "bisect"}, "protocol"),  # not a knob: its own argument
])
def test_protocol_knobs_names_the_bad_key(protocol, settings, named):
    with pytest.raises(ValueError, match=named):
        protocol_knobs(protocol, "hertz", settings)


def test_archive_key_hashes_the_protocol_knobs():
    settings = {"md_dt": 0.1, "bisect_tol": 1e-4}
    for protocol in PROTOCOLS:
        if protocol in MD_OUTPUTS:
            continue  # one job of protocol "paper_md" makes both: below
        spec = packing_spec(simulation_knobs(protocol, "hertz", settings), 64, 0.9, 0.1, 1)
        inputs = archive.key_inputs(spec)
        assert inputs["job"]["simulation"] == {
            "protocol": protocol, "law": "hertz",
            "protocol_settings": protocol_knobs(protocol, "hertz", settings)}
    md = simulation_knobs("paper_md", "hertz", settings)
    assert md["protocol_settings"] == protocol_knobs("paper_md_z6", "hertz", settings) \
        == protocol_knobs("paper_md_knee", "hertz", settings)
    # the jam job builds its record from the key's mapping: the same record as from the
    # whole section
    resolved = simulation_knobs("bisect", "hertz", {"bisect_tol": 1e-4, "pressure_floor": 1e-6})
    record = settings_for({"protocol": "bisect", "law": "hertz",
                           **resolved["protocol_settings"]})
    assert record == BisectSettings(bisect_tol=1e-4)


def test_a_record_holds_one_protocol_and_checks_its_values():
    with pytest.raises(ValueError, match="protocol='extrapolate'"):
        BisectSettings(protocol="extrapolate")
    with pytest.raises(ValueError, match="bisect_tol"):
        BisectSettings(bisect_tol=0.0)
    assert PaperMDSettings(protocol="paper_md_knee").protocol == "paper_md_knee"
    assert BisectSettings(dphi_start=1).dphi_start == 1.0  # an int for a float knob


def _watched(record: DriverSettings):
    """A copy of ``record`` whose class notes every knob read outside the record's own
    bookkeeping (copies made by ``with_`` keep watching into the same set)."""
    names = {f.name for f in fields(record)} - {"protocol", "law"}
    read: set[str] = set()

    class Watched(type(record)):
        def __getattribute__(self, name):
            if name in names:
                caller = sys._getframe(1).f_code
                if caller.co_name not in _BOOKKEEPING and "dataclasses" not in \
                        caller.co_filename:
                    read.add(name)
            return object.__getattribute__(self, name)

    values = {f.name: object.__getattribute__(record, f.name) for f in fields(record)}
    return Watched(**values), read


@pytest.mark.parametrize(("n", "values"), [
    (32, {"protocol": "extrapolate"}),
    (32, {"protocol": "extrapolate", "preparation": "compress", "rungs": False,
          "adaptive_dt": False}),
    (32, {"protocol": "bisect", "max_steps": 300, "bisect_tol": 1e-3}),
    (32, {"protocol": "paper_z6", "max_steps": 300}),
    (32, {"protocol": "paper_z6", "paper_z6_count": "above_h_min"}),
    (64, {"protocol": "paper_md_z6", "max_steps": 300, **MD_FAST}),
])
def test_each_protocol_reads_exactly_the_knobs_its_key_hashes(n, values):
    # max_steps 300: the start's FIRE runs in several chunks, the later ones with a
    # force hint, so the adaptive time step (dt_factor) is exercised by every protocol
    record, read = _watched(settings_for({"max_force_evaluations": 3_000_000, **values}))
    state = initial_state(composition(n, 0.9, 0.25), 1, record.phi_start)
    outcome, _ = run_protocol(record, state, progress=None)
    assert outcome.status == "ok", outcome.reason
    assert read == set(record.knobs())


def test_jam_md_packings_is_both_md_protocols_from_one_compression():
    settings = settings_for({"protocol": "paper_md_z6", **MD_FAST})
    both = jam_md_packings(0.9, 0.1, 2, 64, settings)
    assert [both[name].settings.protocol for name in both] == list(MD_PROTOCOLS)
    state = initial_state(composition(64, 0.9, 0.1), 2, settings.phi_start)
    alone, _ = run_protocol(settings.with_(protocol="paper_md_knee"), state, progress=None)
    assert both["paper_md_knee"].outcome.phi_j == alone.phi_j and math.isfinite(alone.phi_j)
    z6, knee = both["paper_md_z6"], both["paper_md_knee"]  # one compression, its cost once
    assert z6.outcome.trace == knee.outcome.trace and z6.cpu_seconds == knee.cpu_seconds
    assert z6.force_evaluations == knee.force_evaluations and math.isfinite(z6.outcome.phi_j)
    with pytest.raises(ValueError, match="PaperMDSettings"):
        jam_md_packings(0.9, 0.1, 2, 64, settings_for({"protocol": "bisect"}))


@dataclass(frozen=True)
class _StepSettings(DriverSettings):
    """A made-up protocol's record: one compression step of dphi_start."""

    protocol: str = "one_step"
    dphi_start: float = DEFAULTS["dphi_start"]


def _one_step(driver, state, start):
    set_phi(state, state.phi + driver.settings.dphi_start)
    result = driver.minimise(state)
    return Outcome(state.phi, 0.0, state, result)


@pytest.fixture
def one_step_protocol():
    spec = register_protocol(ProtocolSpec(name="one_step", settings=_StepSettings,
                                          run=_one_step))
    yield spec
    del driver_module._REGISTRY[spec.name]


def test_a_new_protocol_is_one_record_and_one_registration(one_step_protocol):
    # registered, it is a protocol like the others: records, knobs, runs
    assert "one_step" in driver_module.registered_protocols()
    knobs = protocol_knobs("one_step", "hertz", {"dphi_start": 0.01, "bisect_tol": 1e-3})
    assert knobs["dphi_start"] == 0.01 and "bisect_tol" not in knobs
    settings = settings_for({"protocol": "one_step", "dphi_start": 0.01})
    state = initial_state(composition(32, 1.0, 0.0), 1, settings.phi_start)
    outcome, driver = run_protocol(settings, state, progress=None)
    assert outcome.phi_j == pytest.approx(settings.phi_start + 0.01, abs=1e-12)
    assert driver.minimisations == 2  # the start and the step
    with pytest.raises(ValueError, match="already registered"):
        register_protocol(one_step_protocol)


def test_registration_needs_schema_keys():
    @dataclass(frozen=True)
    class Odd(DriverSettings):
        protocol: str = "odd"
        stiffness_ratio: float = 2.0

    with pytest.raises(ValueError, match="stiffness_ratio"):
        register_protocol(ProtocolSpec(name="odd", settings=Odd, run=_one_step))
    assert "odd" not in driver_module.registered_protocols()


def test_cli_and_docs_list_the_registered_protocols():
    jam = next(a for a in build_parser()._subparsers._group_actions[0].choices["jam"]._actions
               if "--protocol" in a.option_strings)
    listed = re.search(r"one of (.*) \(default", jam.help).group(1).split(", ")
    assert tuple(listed) == PROTOCOLS
    text = (ROOT / "docs" / "jamming.md").read_text()
    table = text.split("## The protocols", 1)[1].split("\n\n", 2)[1]
    rows = [line for line in table.splitlines() if line.startswith("| `")]
    assert tuple(re.match(r"\| `(\w+)`", row).group(1) for row in rows) == PROTOCOLS
