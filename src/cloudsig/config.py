"""Checks on the workflow configuration that a JSON schema cannot express.

The schema (``workflow/schemas/config.schema.yaml``) rejects unknown keys, wrong types and
out-of-range values; :func:`check_config` adds the cross-field rules. Both run when the
Snakefile is parsed, before any job starts, and every error names the key.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cloudsig.errors import ConfigError


def validate_schema(config: Mapping[str, Any], schema_path: str | Path) -> None:
    """Validate ``config`` against the JSON schema; the first error names its dotted key.

    For an unknown key the message lists the allowed keys; for a bad value the allowed values
    (enum) or the expected type and range.
    """
    import jsonschema
    import yaml

    schema = yaml.safe_load(Path(schema_path).read_text(encoding="utf-8"))
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: (len(e.path), list(map(str, e.path))))
    if not errors:
        return
    error = errors[0]
    key = ".".join(str(part) for part in error.path) or "<top level>"
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        unexpected = sorted(set(error.instance) - set(allowed))
        prefix = f"{key}." if error.path else ""
        raise ConfigError(f"{prefix}{unexpected[0]}", f"unknown key; allowed keys here: {', '.join(allowed)}")
    if error.validator == "enum":
        raise ConfigError(key, f"{error.instance!r} is not allowed; allowed values: {error.validator_value}")
    if error.validator == "required":
        raise ConfigError(key, error.message)
    description = error.schema.get("description", "")
    raise ConfigError(key, f"{error.message}" + (f" ({description})" if description else ""))


def check_config(config: Mapping[str, Any]) -> None:
    """Raise :class:`ConfigError` naming the key for any inconsistent setting."""
    dataset = config["dataset"]
    if dataset["kind"] == "folder":
        root = dataset.get("root")
        if not root:
            raise ConfigError("dataset.root", "required when dataset.kind is 'folder'")
        if not Path(root).is_dir():
            raise ConfigError("dataset.root", f"folder {root!r} does not exist")
    elif dataset.get("classes"):
        from cloudsig.data.generator import CLASS_COUNTS

        unknown = sorted(set(dataset["classes"]) - set(CLASS_COUNTS))
        if unknown:
            raise ConfigError(
                "dataset.classes",
                f"unknown classes {unknown}; allowed: {', '.join(CLASS_COUNTS)}",
            )
    thresholds = list(config["size_classes"]["thresholds_cm3"])
    if thresholds != sorted(thresholds) or len(set(thresholds)) != len(thresholds):
        raise ConfigError("size_classes.thresholds_cm3", f"must be strictly increasing, got {thresholds}")
    folds = config.get("evaluation", {}).get("cv", {}).get("folds", 10)
    if config.get("evaluation", {}).get("protocol") == "holdout" and dataset["kind"] != "folder":
        raise ConfigError(
            "evaluation.protocol",
            "'holdout' needs a folder dataset with train/ and test/ splits; use 'cv' for synthetic data",
        )
    if folds < 2:
        raise ConfigError("evaluation.cv.folds", "must be at least 2")
    check_recognizer(config)


def check_recognizer(config: Mapping[str, Any]) -> None:
    """Raise :class:`ConfigError` naming the key for a recognizer candidate that cannot be built:
    an unknown vector, a vector of shape functions or views with ``shape_functions.enabled`` or
    ``views.enabled`` false, an
    unknown model or hyperparameter."""
    from cloudsig.catalog.descriptors import BEYOND_VECTORS, part_setting, vector_parts
    from cloudsig.catalog.models import MODELS

    settings = config.get("recognizer")
    if not settings or settings.get("choice") == "none":
        return
    for k, vector in enumerate(settings["vectors"]):
        try:
            parts = vector_parts(vector)
        except ValueError as error:
            raise ConfigError(f"recognizer.vectors[{k}]", str(error)) from None
        bases = [part_setting(p)[0] for p in parts]
        for section in ("shape_functions", "views"):
            needed = any(BEYOND_VECTORS[b].histograms == section for b in bases if b in BEYOND_VECTORS)
            if needed and not (config.get(section) or {}).get("enabled"):
                raise ConfigError(f"recognizer.vectors[{k}]", f"{vector!r} needs {section}.enabled: true")
    for name, spec in settings["models"].items():
        if spec["model"] not in MODELS:
            raise ConfigError(f"recognizer.models.{name}.model", f"unknown model {spec['model']!r}; use {sorted(MODELS)}")
        for section, values in (spec.get("hyperparameters") or {}).items():
            known = (config.get("learning", {}).get("hyperparameters") or {}).get(section)
            if known is None or not isinstance(values, Mapping):
                raise ConfigError(f"recognizer.models.{name}.hyperparameters.{section}", "unknown section")


def load_config(path: str) -> dict:
    """The YAML configuration file at ``path`` (the command line's ``--config``)."""
    import yaml

    with open(path, encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def read_config(path: str) -> dict:
    """:func:`load_config` with a one-line :class:`CloudsigError` naming the file when it is
    missing, unreadable, not YAML or not a mapping."""
    import yaml

    from cloudsig.errors import CloudsigError

    try:
        config = load_config(path)
    except FileNotFoundError:
        raise CloudsigError(f"config file not found: {path}") from None
    except OSError as error:
        raise CloudsigError(f"cannot read config file {path}: {error.strerror or error}") from None
    except yaml.YAMLError as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise CloudsigError(f"config file {path} is not valid YAML: {reason}") from None
    if not isinstance(config, dict):
        raise CloudsigError(f"config file {path} does not hold a mapping of sections")
    return config


def packaged_defaults() -> dict:
    """The feature settings packaged with cloudsig (``cloudsig/catalog/feature_defaults.yaml``)."""
    from importlib import resources

    import yaml

    text = resources.files("cloudsig.catalog").joinpath("feature_defaults.yaml").read_text(encoding="utf-8")
    return yaml.safe_load(text)
