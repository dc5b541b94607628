"""The one config loader: config.yaml validated against the package's JSON schema.

The schema (``schemas/config.schema.yaml``) is the single definition of every key,
its allowed range and its default. Snakemake's ``validate`` uses the same file, so
the workflow and the Python API agree on what a valid config is.
"""

from __future__ import annotations

import copy
import functools
import json
import math
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

if TYPE_CHECKING:  # theory is imported where it is used: jamming reads this module
    from .theory.closures import Closure


class ConfigError(ValueError):
    """An invalid configuration; the message names the key and the allowed range.

    ``key``: the dotted config key ("grid.seeds.0"); ``problem``: the message
    without the key (the CLI names its own flag instead).
    """

    def __init__(self, message: str, key: str = "", problem: str = ""):
        super().__init__(message)
        self.key = key
        self.problem = problem or message


def schema_path() -> Path:
    """Path of the config JSON schema (YAML) shipped with the package."""
    return Path(str(resources.files("loosejam") / "schemas" / "config.schema.yaml"))


@functools.lru_cache(maxsize=1)
def _schema_text() -> str:
    return schema_path().read_text()


@functools.lru_cache(maxsize=1)
def _parsed_schema() -> dict[str, Any]:
    return yaml.safe_load(_schema_text())


def _schema() -> dict[str, Any]:
    # parsed once per process (a YAML parse costs ~0.1 s and a workflow asks dozens of
    # times); a copy each time, as callers may fill in or edit what they get
    return copy.deepcopy(_parsed_schema())


def settings_schema() -> dict[str, Any]:
    """JSON schema of the protocol settings: one object, every knob of every protocol.

    The fields are ``simulation.protocol_settings`` of the config schema plus
    ``simulation.law`` and ``simulation.protocol``, the one definition of each
    field's type, range and default (each protocol's settings record,
    ``loosejam.jamming.protocols``, holds the ones it reads).
    """
    simulation = _schema()["properties"]["simulation"]["properties"]
    block = copy.deepcopy(simulation["protocol_settings"])
    block["properties"] = {"protocol": simulation["protocol"], "law": simulation["law"],
                           **block["properties"]}
    return block


def settings_defaults() -> dict[str, Any]:
    """Field -> default of every protocol setting (protocol and law included), read
    from the schema."""
    return {name: copy.deepcopy(sub["default"])
            for name, sub in settings_schema()["properties"].items()}


def _allowed(rule: Mapping[str, Any]) -> str:
    allowed = [f"{word}={rule[word]}" for word in
               ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum", "enum", "type",
                "minItems") if word in rule]
    return f" (allowed: {', '.join(allowed)})" if allowed else ""


def _error_message(error) -> tuple[str, str, str]:
    key = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    rule = error.schema
    if error.validator == "additionalProperties" and isinstance(rule.get("properties"), dict):
        unknown = sorted(set(error.instance) - set(rule["properties"]))
        problem = (f"unknown key(s) {unknown} (allowed: {sorted(rule['properties'])})")
        return f"config key {key!r}: {problem}", key, problem
    description = rule.get("description")
    problem = f"{error.message}{_allowed(rule)}" + (
        f" -- {' '.join(description.split())}" if description else ""
    )
    return f"config key {key!r}: {problem}", key, problem


def _config_error(error) -> ConfigError:
    return ConfigError(*_error_message(error))


@functools.lru_cache(maxsize=1)
def _settings_validator():
    import jsonschema

    schema = settings_schema()
    return jsonschema.validators.validator_for(schema)(schema)


def check_protocol_settings(values: Mapping[str, Any]) -> None:
    """Check protocol settings (any subset of the fields) against the schema and each other.

    The one set of rules behind the protocols' settings records (their
    ``__post_init__``) and the config's ``simulation`` section: types, ranges and
    enums from the schema, finite numbers, and ``quench_phi >= phi_start`` when both
    are given (the quench goes up from the start).

    Raises:
        ValueError: ``"<field>=<value>: <what is wrong>"`` for the first bad field.
    """
    errors = sorted(_settings_validator().iter_errors(dict(values)),
                    key=lambda e: [str(p) for p in e.absolute_path])
    if errors:
        error = errors[0]
        path = [str(p) for p in error.absolute_path]
        name = ".".join(path) or "settings"
        value = error.instance
        raise ValueError(f"{name}={value!r}: {error.message}{_allowed(error.schema)}")
    for name, value in values.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"{name}={value!r}: must be a finite number")
    if {"quench_phi", "phi_start"} <= set(values) and values["quench_phi"] < values["phi_start"]:
        raise ValueError(
            f"quench_phi={values['quench_phi']!r} is below phi_start={values['phi_start']!r}: "
            "the quench goes up from the random start; set quench_phi >= phi_start"
        )


def _parse_value(text: str):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def parse_overrides(pairs: Sequence[str]) -> dict[str, Any]:
    """``["key=value", ...]`` (the CLI's ``--set``) -> {key: value}.

    Values are parsed as int, else float, else JSON (``true``, ``{"dt_max": 1.0}``),
    else kept as text. Raises ValueError for an item without ``=``.
    """
    out = {}
    for pair in pairs:
        if "=" not in pair:
            raise ValueError(f"--set {pair!r}: expected key=value")
        key, value = pair.split("=", 1)
        out[key.strip()] = _parse_value(value.strip())
    return out


def validate_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """Validate ``config`` and return a copy with every default filled in.

    Raises:
        ConfigError: naming the first offending key, what is wrong, and the allowed
            range or values from the schema.
    """
    import jsonschema

    schema = _schema()
    validator_class = jsonschema.validators.validator_for(schema)

    def set_defaults(validator, properties, instance, schema_):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validator_class.VALIDATORS["properties"](validator, properties, instance,
                                                            schema_)

    def fill_additional(validator, additional, instance, schema_):
        if isinstance(instance, dict) and isinstance(additional, dict):
            for value in instance.values():
                if isinstance(value, dict):
                    for name, sub in additional.get("properties", {}).items():
                        if "default" in sub and name not in value:
                            value[name] = copy.deepcopy(sub["default"])
        yield from validator_class.VALIDATORS["additionalProperties"](
            validator, additional, instance, schema_
        )

    filling = jsonschema.validators.extend(
        validator_class,
        {"properties": set_defaults, "additionalProperties": fill_additional},
    )
    filled = copy.deepcopy(dict(config))
    errors = sorted(filling(schema).iter_errors(filled),
                    key=lambda e: [str(p) for p in e.absolute_path])
    if errors:
        raise _config_error(errors[0])
    # Defaults fill during validation; validate once more so filled values are checked.
    errors = list(validator_class(schema).iter_errors(filled))
    if errors:
        raise _config_error(errors[0])
    _check_simulation(filled)
    _check_accuracy(filled)
    return filled


def settings_values(simulation: Mapping[str, Any]) -> dict[str, Any]:
    """The flat protocol settings (protocol, law and every knob) of a (validated)
    ``simulation`` section: what ``loosejam.jamming.settings_for`` takes."""
    return {"protocol": simulation["protocol"], "law": simulation["law"],
            **simulation["protocol_settings"]}


def _check_simulation(config: Mapping[str, Any]) -> None:
    """What the schema cannot say about the protocol settings (one field against another)."""
    try:
        check_protocol_settings(settings_values(config["simulation"]))
    except ValueError as exc:
        name = str(exc).split("=", 1)[0]
        key = ("simulation." + name if name in ("law", "protocol")
               else "simulation.protocol_settings." + name)
        raise ConfigError(f"config key {key!r}: {exc}", key, str(exc)) from None


def _check_accuracy(config: Mapping[str, Any]) -> None:
    """What the schema cannot say about the accuracy section: names, knobs, references.

    That a method's knob is one its protocol reads is checked where the protocols are
    known (``loosejam.jamming.accuracy.method_settings``).
    """
    section = config["accuracy"]
    first = section["points"][0]
    if not (first["size_ratio"] == 1.0 or first["x_small"] in (0.0, 1.0)):
        raise ConfigError("config key 'accuracy.points.0': the first point must be the mono "
                          f"packing (R_r = 1 or X_s = 0 or 1), got {first}")
    names = [m["name"] for m in section["methods"]]
    simulation = config["simulation"]
    base = {"law": simulation["law"], **simulation["protocol_settings"]}
    knobs = sorted(simulation["protocol_settings"])
    for k, method in enumerate(section["methods"]):
        key = f"accuracy.methods.{k}"
        if names.count(method["name"]) > 1:
            raise ConfigError(f"config key '{key}.name': {method['name']!r} is used twice")
        if method["knob"] not in knobs:
            raise ConfigError(f"config key '{key}.knob': {method['knob']!r} is not a protocol "
                              f"setting (one of {knobs})")
        unknown = sorted(set(method["settings"]) - {*knobs, "law"})
        if unknown:
            raise ConfigError(f"config key '{key}.settings': {unknown[0]!r} is not a protocol "
                              f"setting (one of law, {', '.join(knobs)})")
        for level in method["levels"]:
            try:
                check_protocol_settings({**base, **method["settings"],
                                         "protocol": method["protocol"],
                                         method["knob"]: level})
            except (TypeError, ValueError) as exc:
                raise ConfigError(f"config key '{key}.levels': {level!r}: {exc}") from None
    strategy = section["strategy"]
    if strategy["method"] not in names:
        raise ConfigError(f"config key 'accuracy.strategy.method': {strategy['method']!r} is "
                          f"not among the methods {names}")
    levels = section["methods"][names.index(strategy["method"])]["levels"]
    if strategy["level"] >= len(levels):
        raise ConfigError(f"config key 'accuracy.strategy.level': {strategy['level']} but "
                          f"method {strategy['method']!r} has {len(levels)} levels")
    resolutions = section["theory_resolutions"]
    smallest = min(resolutions)
    if any((n - 1) % (smallest - 1) for n in resolutions):
        raise ConfigError("config key 'accuracy.theory_resolutions': each n - 1 must be a "
                          f"multiple of the smallest n - 1, got {resolutions}")


def load_config(path: str | Path) -> dict[str, Any]:
    """Read a YAML config file and validate it (see ``validate_config``).

    Raises:
        ConfigError: invalid content; FileNotFoundError: no such file.
    """
    text = Path(path).read_text()
    data = yaml.safe_load(text) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the top level must be a mapping of keys")
    return validate_config(data)


def closures_from_config(theory: Mapping[str, Any]) -> dict[str, Closure]:
    """Label -> Closure from the validated ``theory`` section."""
    from .theory.closures import Closure

    return {
        label: Closure(spec["kind"], float(spec.get("n_l", 1.0)), float(spec.get("n_s", 1.0)))
        for label, spec in theory["closures"].items()
    }
