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
    return filled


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
