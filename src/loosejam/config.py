"""The one config loader: config.yaml validated against the package's JSON schema.

The schema (``schemas/config.schema.yaml``) is the single definition of every key,
its allowed range and its default. Snakemake's ``validate`` uses the same file, so
the workflow and the Python API agree on what a valid config is.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from .theory.closures import Closure


class ConfigError(ValueError):
    """An invalid configuration; the message names the key and the allowed range."""


def schema_path() -> Path:
    """Path of the config JSON schema (YAML) shipped with the package."""
    return Path(str(resources.files("loosejam") / "schemas" / "config.schema.yaml"))


def _schema() -> dict[str, Any]:
    return yaml.safe_load(schema_path().read_text())


def _error_message(error) -> str:
    key = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    rule = error.schema
    allowed = []
    for word in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum", "enum",
                 "type", "minItems"):
        if word in rule:
            allowed.append(f"{word}={rule[word]}")
    hint = f" (allowed: {', '.join(allowed)})" if allowed else ""
    description = rule.get("description")
    return f"config key {key!r}: {error.message}{hint}" + (
        f" -- {description}" if description else ""
    )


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
    errors = sorted(filling(schema).iter_errors(filled), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError(_error_message(errors[0]))
    # Defaults fill during validation; validate once more so filled values are checked.
    errors = list(validator_class(schema).iter_errors(filled))
    if errors:
        raise ConfigError(_error_message(errors[0]))
    _check_accuracy(filled)
    return filled


def _check_accuracy(config: Mapping[str, Any]) -> None:
    """What the schema cannot say about the accuracy section: names, knobs, references."""
    from .jamming.protocols import ProtocolSettings

    section = config["accuracy"]
    first = section["points"][0]
    if not (first["size_ratio"] == 1.0 or first["x_small"] in (0.0, 1.0)):
        raise ConfigError("config key 'accuracy.points.0': the first point must be the mono "
                          f"packing (R_r = 1 or X_s = 0 or 1), got {first}")
    names = [m["name"] for m in section["methods"]]
    simulation = config["simulation"]
    base = {"law": simulation["law"], **simulation["protocol_settings"]}
    for k, method in enumerate(section["methods"]):
        key = f"accuracy.methods.{k}"
        if names.count(method["name"]) > 1:
            raise ConfigError(f"config key '{key}.name': {method['name']!r} is used twice")
        if method["knob"] not in ProtocolSettings.__dataclass_fields__:
            raise ConfigError(f"config key '{key}.knob': {method['knob']!r} is not a protocol "
                              f"setting (one of {sorted(ProtocolSettings.__dataclass_fields__)})")
        for level in method["levels"]:
            try:
                ProtocolSettings.from_mapping({**base, **method["settings"],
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
    return {
        label: Closure(spec["kind"], float(spec.get("n_l", 1.0)), float(spec.get("n_s", 1.0)))
        for label, spec in theory["closures"].items()
    }
