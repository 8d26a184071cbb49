"""Typed configuration: frozen dataclasses built from plain mappings (YAML, ROS parameters). Unknown keys and bad
values are errors that name the source, the field, what was expected and what was given."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, ClassVar, Protocol, TypeVar

import yaml


class Dataclass(Protocol):
    """A dataclass (its class or an instance), what dataclasses.fields reads."""

    __dataclass_fields__: ClassVar[dict[str, dataclasses.Field[Any]]]


T = TypeVar("T", bound=Dataclass)


class ConfigError(ValueError):
    """A configuration value is missing, unknown or out of range; the message names the file or field."""


def positive(x: float) -> bool:
    return x > 0


def non_negative(x: float) -> bool:
    return x >= 0


def unit_interval(x: float) -> bool:
    return 0.0 <= x <= 1.0


def constraint(check: Any, what: str) -> dict:
    """Field metadata: `check(value)` must hold, `what` says what was expected (for the error)."""
    return {"check": check, "what": what}


def read_yaml(path: str | Path) -> Any:
    """A YAML file's contents; an unreadable, non-text or malformed file is one ConfigError naming it."""
    try:
        return yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}") from None


def merge(base: dict, overrides: dict | None) -> dict:
    """`overrides` over `base`, section by section (a nested mapping replaces only the keys it names)."""
    out = dict(base)
    for key, value in (overrides or {}).items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def from_dict(cls: type[T], data: dict | None, source: str = "config", prefix: str = "") -> T:
    """Build a config dataclass from a (possibly partial) mapping; unknown keys and bad values name their field.
    A check across fields (a dataclass's __post_init__) still names the source."""
    try:
        return _from_dict(cls, data, source, prefix)
    except ConfigError as exc:
        if prefix or str(exc).startswith(source):
            raise
        raise ConfigError(f"{source}: {exc}") from None


def load(cls: type[T], path: str | Path, overrides: dict | None = None) -> T:
    """A config dataclass from a YAML file, with `overrides` merged over it."""
    data = read_yaml(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    return from_dict(cls, merge(data, overrides), source=str(path))


def _from_dict(cls: type[T], data: dict | None, source: str, prefix: str) -> T:
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: field '{prefix.rstrip('.') or cls.__name__}': expected a mapping, got {data!r}")
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(data) - set(names)
    if unknown:
        raise ConfigError(f"{source}: unknown field(s) {sorted(prefix + k for k in unknown)}; allowed: {sorted(names)}")
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        f = names[name]
        fname = prefix + name
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            # The default's type is what a given value is checked and converted against.
            raise TypeError(f"{cls.__name__}.{name} has no default, so the config cannot check its values")
        if dataclasses.is_dataclass(default) and not isinstance(default, type):  # a nested section
            kwargs[name] = _from_dict(type(default), value, source, fname + ".")
            continue
        kwargs[name] = _coerce(value, default, fname, source)
        check = f.metadata.get("check")
        if check is not None and not check(kwargs[name]):
            raise ConfigError(f"{source}: field '{fname}': expected {f.metadata['what']}, got {value!r}")
    return cls(**kwargs)


def _coerce(value: Any, default: Any, fname: str, source: str) -> Any:
    kind = type(default)
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise ConfigError(f"{source}: field '{fname}': expected a finite number, got {value!r}")
        return float(value)
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{source}: field '{fname}': expected an integer, got {value!r}")
        return value
    if kind is tuple and isinstance(value, list):  # YAML and ROS parameters have lists, a frozen config tuples
        return tuple(value)
    if not isinstance(value, kind):
        raise ConfigError(f"{source}: field '{fname}': expected {kind.__name__}, got {value!r}")
    return value
