"""config.yaml validation: defaults fill, bad values stop with the key and the range."""

from pathlib import Path

import pytest
import yaml

from loosejam.config import ConfigError, load_config, schema_path, validate_config

from .workflow_copy import snakemake, workflow_copy

ROOT = Path(__file__).resolve().parents[1]


def test_default_config_is_valid_and_complete():
    config = load_config(ROOT / "config.yaml")
    assert config["theory"]["closures"]["fitted"] == {
        "kind": "bmcsl_modified", "n_l": 0.40, "n_s": 0.85
    }
    assert validate_config({}) == validate_config({"grid": {}, "theory": {}})


def test_defaults_fill_nested_closure_exponents():
    config = validate_config({"theory": {"closures": {"cs": {"kind": "bmcsl"}}}})
    assert config["theory"]["closures"] == {"cs": {"kind": "bmcsl", "n_l": 1.0, "n_s": 1.0}}


BAD_CONFIGS = [
    ({"grid": {"size_ratio": [0.0, 0.5]}}, "grid.size_ratio.0", "exclusiveMinimum=0"),
    ({"grid": {"size_ratio": [1.01]}}, "grid.size_ratio.0", "maximum=1"),
    ({"grid": {"x_small": [0.5, 1.5]}}, "grid.x_small.1", "maximum=1"),
    ({"grid": {"x_small": [-0.1]}}, "grid.x_small.0", "minimum=0"),
    ({"grid": {"x_small": []}}, "grid.x_small", "minItems=1"),
    ({"theory": {"phi_cp": "abc"}}, "theory.phi_cp", "type=number"),
    ({"grid": {"sise_ratio": [0.5]}}, "grid", "sise_ratio"),
    ({"theory": {"closures": {"x": {"kind": "hnc"}}}}, "theory.closures.x.kind", "enum"),
    ({"theory": {"closures": {"x": {"kind": "bmcsl", "n_l": 0}}}}, "theory.closures.x.n_l",
     "exclusiveMinimum"),
    # the accuracy study: what the schema cannot say is checked by name too
    ({"accuracy": {"strategy": {"method": "nope"}}}, "accuracy.strategy.method", "not among"),
    ({"accuracy": {"strategy": {"level": 7}}}, "accuracy.strategy.level", "has 5 levels"),
    ({"accuracy": {"methods": [{"name": "a", "protocol": "bisect", "knob": "bisect_tolerance",
                                "levels": [1e-3, 1e-4], "n_particles": [64],
                                "seeds": [1, 2]}]}},
     "accuracy.methods.0.knob", "not a protocol setting"),
    ({"accuracy": {"methods": [{"name": "a", "protocol": "bisect", "knob": "bisect_tol",
                                "levels": [1e-3, 1e-4], "n_particles": [64], "seeds": [1, 2],
                                "settings": {"bisect_tolerance": 1e-3}}]}},
     "accuracy.methods.0.settings", "not a protocol setting"),
    ({"accuracy": {"methods": [{"name": "a", "protocol": "bisect", "knob": "bisect_tol",
                                "levels": [1e-3, -1.0], "n_particles": [64],
                                "seeds": [1, 2]}]}},
     "accuracy.methods.0.levels", "-1.0"),
    ({"accuracy": {"points": [{"size_ratio": 0.9, "x_small": 0.1},
                              {"size_ratio": 1.0, "x_small": 0.0}]}},
     "accuracy.points.0", "mono"),
    ({"accuracy": {"theory_resolutions": [11, 16]}}, "accuracy.theory_resolutions", "multiple"),
]


@pytest.mark.parametrize(("config", "key", "allowed"), BAD_CONFIGS)
def test_invalid_value_raises_naming_key_and_range(config, key, allowed):
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    assert f"'{key}'" in str(info.value)
    assert allowed in str(info.value)


def _snakemake(workdir: Path, *args: str):
    return snakemake(workdir, "--cores", "1", *args, timeout=300)


@pytest.mark.parametrize(("config", "key", "allowed"), BAD_CONFIGS[:7])
def test_workflow_stops_before_any_job_on_invalid_config(tmp_path, config, key, allowed):
    workdir = workflow_copy(tmp_path)
    (workdir / "bad.yaml").write_text(yaml.safe_dump(config))
    result = _snakemake(workdir, "results/theory.nc", "--configfile", "bad.yaml")
    assert result.returncode != 0
    assert f"'{key}'" in result.stderr + result.stdout
    assert not (workdir / "results").exists()


def test_theory_rule_writes_dataset_on_fresh_checkout(tmp_path):
    import xarray as xr

    workdir = workflow_copy(tmp_path)
    (workdir / "small.yaml").write_text(
        yaml.safe_dump({"theory": {"fine_grid": {"n_size_ratio": 11, "n_x_small": 13}}})
    )
    result = _snakemake(workdir, "results/theory.nc", "--configfile", "small.yaml")
    assert result.returncode == 0, result.stderr
    with xr.open_dataset(workdir / "results" / "theory.nc") as ds:
        assert ds.sizes["Rr"] == 6 and ds.sizes["Xs"] == 10
        assert ds.sizes["Rr_fine"] == 11 and ds.sizes["Xs_fine"] == 13
        assert list(ds.closure.values) == ["original", "fitted", "bmcsl", "percus_yevick"]
        assert ds.phi_rcp.attrs["units"] == "1" and "long_name" in ds.delta.attrs
        assert ds.attrs["Conventions"].startswith("CF") and "config_json" in ds.attrs
        assert bool(ds.phi_rcp.notnull().all()) and bool(ds.delta_fine.notnull().all())
        # Mono columns of the coarse grid are exactly the mono value.
        assert float(abs(ds.delta.sel(Xs=0.0)).max()) < 1e-12


SCHEMA_TYPES = {float: "number", int: "integer", str: "string", bool: "boolean",
                dict: "object"}


def test_schema_and_protocol_settings_agree_field_by_field():
    # The schema is the one definition of every protocol knob: each field of each
    # registered protocol's settings record is a schema key with the same type and
    # default, and every schema key is read by some protocol.
    import typing
    from dataclasses import MISSING, fields

    from loosejam.config import settings_schema
    from loosejam.jamming import PREPARATIONS, PROTOCOLS, settings_for
    from loosejam.jamming.protocols import protocol_spec

    schema = settings_schema()["properties"]
    held = set()
    for protocol in PROTOCOLS:
        record = protocol_spec(protocol).settings
        hints = typing.get_type_hints(record)
        defaults = record(protocol=protocol)
        for f in fields(record):
            held.add(f.name)
            rule = schema[f.name]
            origin = typing.get_origin(hints[f.name]) or hints[f.name]
            assert rule["type"] == SCHEMA_TYPES[origin], (protocol, f.name)
            if f.name == "protocol":
                continue  # each record's default is its own protocol
            default = f.default if f.default is not MISSING else f.default_factory()
            assert default == rule["default"] == getattr(defaults, f.name), (protocol, f.name)
            assert type(default) is origin or (origin is float and type(default) is int), f.name
    assert held == set(schema)
    assert tuple(schema["preparation"]["enum"]) == PREPARATIONS
    # the FIRE block lists exactly the engine's FIRE parameters (their defaults are the
    # engine's: a key left out keeps it)
    from loosejam.dem.scene import FireParams

    assert sorted(schema["fire"]["properties"]) == sorted(f.name for f in fields(FireParams))
    # the config's law default is the engine's
    from loosejam.dem.laws import DEFAULT_LAW

    assert schema["law"]["default"] == DEFAULT_LAW
    # the filled config's simulation section is the package's defaults
    simulation = validate_config({})["simulation"]
    default_record = protocol_spec(schema["protocol"]["default"]).settings()
    assert settings_for(
        {"law": simulation["law"], "protocol": simulation["protocol"],
         **simulation["protocol_settings"]}) == default_record


def test_every_protocol_list_of_the_schema_is_the_registry():
    # simulation.protocol, accuracy.methods[].protocol and robustness.protocols name
    # exactly the registered protocols, in registration order.
    from loosejam.jamming import PROTOCOLS

    sections = yaml.safe_load(schema_path().read_text())["properties"]
    simulation = sections["simulation"]["properties"]["protocol"]
    methods = sections["accuracy"]["properties"]["methods"]["items"]["properties"]["protocol"]
    robustness = sections["robustness"]["properties"]["protocols"]["items"]
    for rule in (simulation, methods, robustness):
        assert tuple(rule["enum"]) == PROTOCOLS


def test_config_yaml_repeats_no_protocol_default():
    # A knob's default lives in the schema only: config.yaml sets the knobs it changes.
    raw = yaml.safe_load((ROOT / "config.yaml").read_text())["simulation"]
    defaults = validate_config({})["simulation"]["protocol_settings"]
    for key, value in (raw.get("protocol_settings") or {}).items():
        assert defaults[key] != value, key


def test_paper_rule_target_is_not_the_theory_target():
    from loosejam.config import settings_schema

    assert "z_target" not in settings_schema()["properties"]
    config = validate_config({"theory": {"z_target": 5.0},
                              "simulation": {"protocol_settings": {"paper_z_target": 4.0}}})
    assert config["theory"]["z_target"] == 5.0
    assert config["simulation"]["protocol_settings"]["paper_z_target"] == 4.0


BAD_SETTINGS = [
    ({"quench_phi": 0.3}, "simulation.protocol_settings.quench_phi",
     "quench_phi=0.3 is below phi_start=0.55"),
    ({"skin": 0.0}, "simulation.protocol_settings.skin", "exclusiveMinimum=0"),
    ({"fire": {"f_dec": 1.5}}, "simulation.protocol_settings.fire.f_dec", "maximum=1"),
    ({"adaptive_dt": "yes"}, "simulation.protocol_settings.adaptive_dt", "type=boolean"),
]


@pytest.mark.parametrize(("settings", "key", "message"), BAD_SETTINGS)
def test_bad_protocol_setting_names_key_and_values(settings, key, message):
    with pytest.raises(ConfigError) as info:
        validate_config({"simulation": {"protocol_settings": settings}})
    assert info.value.key == key and f"'{key}'" in str(info.value)
    assert message in str(info.value)
