"""Type and value checks of frozen dataclass fields, shared by the env, suite and tolerance configs.

:func:`check_fields` type-checks every field against its annotation (an ``int`` given for a
``float`` becomes a ``float``; nothing else is coerced); :func:`require` raises naming the field
and the bad value; :func:`from_dict` applies a dict of overrides, rejecting unknown keys.
"""

from __future__ import annotations

import math
import types
import typing
from dataclasses import fields, replace
from typing import Any, Literal, Union


def type_error(owner: str, name: str, value: Any, expected: str) -> ValueError:
    return ValueError(f"{owner}.{name} must be {expected}, got {value!r} ({type(value).__name__})")


def checked(owner: str, name: str, value: Any, hint: Any) -> Any:
    """``value`` checked against the type ``hint`` (an int for a float becomes a float)."""
    origin = typing.get_origin(hint)
    if origin in (Union, types.UnionType):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        (inner,) = [a for a in args if a is not type(None)]
        return checked(owner, name, value, inner)
    if origin is tuple:  # a fixed-length tuple; YAML and JSON give lists
        args = typing.get_args(hint)
        if not isinstance(value, (tuple, list)) or len(value) != len(args):
            raise type_error(owner, name, value, f"a sequence of {len(args)}")
        return tuple(checked(owner, name, v, a) for v, a in zip(value, args, strict=True))
    if origin is Literal:
        choices = typing.get_args(hint)
        if value not in choices:
            raise ValueError(f"{owner}.{name} must be one of {list(choices)}, got {value!r}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise type_error(owner, name, value, "a number")
        if not math.isfinite(value):
            raise ValueError(f"{owner}.{name} must be finite, got {value!r}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise type_error(owner, name, value, "an integer")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise type_error(owner, name, value, "a bool")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise type_error(owner, name, value, "a string")
        return value
    if isinstance(hint, type):
        if not isinstance(value, hint):
            raise type_error(owner, name, value, f"a {hint.__name__}")
        return value
    raise TypeError(f"unsupported field type {hint!r} for {owner}.{name}")  # a bug here, not input


def check_fields(obj: Any) -> None:
    """Type-check every field of the frozen dataclass ``obj`` in place."""
    owner = type(obj).__name__
    hints = typing.get_type_hints(type(obj))
    for f in fields(obj):
        value = checked(owner, f.name, getattr(obj, f.name), hints[f.name])
        object.__setattr__(obj, f.name, value)


def require(owner: str, name: str, value: object, ok: bool, what: str) -> None:
    if not ok:
        raise ValueError(f"{owner}.{name} must be {what}, got {value!r}")


def from_dict(cls: type, values: Any, base: Any, where: str) -> Any:
    """``base`` with the entries of the dict ``values`` replaced (unknown keys rejected)."""
    if isinstance(values, cls):
        return values
    if not isinstance(values, dict):
        raise ValueError(f"{where} must be a dict or a {cls.__name__}, got {values!r}")
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in {where}; known: {sorted(known)}")
    return replace(base, **values)
