"""Type and value checks of frozen dataclass fields: the one toolkit of every config (env,
suite, tolerance and training configs).

:func:`check_value` checks a value against a type hint, :func:`check_fields` every field of a
dataclass against its annotation (an ``int`` given for a ``float`` becomes a ``float``, a list
for a tuple a tuple; nothing else is coerced); :func:`require` raises naming the field and the
bad value; :func:`from_dict` applies a dict of overrides, rejecting unknown keys.
"""

from __future__ import annotations

import math
import types
import typing
from dataclasses import fields, replace
from typing import Any, Literal, Union


def type_error(where: str, value: Any, expected: str) -> ValueError:
    return ValueError(f"{where} must be {expected}, got {value!r} ({type(value).__name__})")


def check_value(where: str, value: Any, hint: Any) -> Any:
    """``value`` checked against the type ``hint`` (an int for a float becomes a float, a list
    for a tuple a tuple); ``ValueError`` naming ``where`` and the bad value. Hints: ``float``,
    ``int``, ``bool``, ``str``, a class, ``Literal``, ``X | None`` and other unions (the first
    that fits), ``tuple[X, Y]`` (fixed length) and ``tuple[X, ...]``."""
    origin = typing.get_origin(hint)
    if origin in (Union, types.UnionType):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        errors = []
        for arg in (a for a in args if a is not type(None)):
            try:
                return check_value(where, value, arg)
            except ValueError as e:
                errors.append(str(e))
        raise ValueError(" or ".join(errors))
    if origin is tuple:  # YAML and JSON give lists
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            if not isinstance(value, (tuple, list)):
                raise type_error(where, value, "a list")
            return tuple(check_value(f"{where}[{i}]", v, args[0]) for i, v in enumerate(value))
        if not isinstance(value, (tuple, list)) or len(value) != len(args):
            raise type_error(where, value, f"a sequence of {len(args)}")
        return tuple(check_value(where, v, a) for v, a in zip(value, args, strict=True))
    if origin is Literal:
        choices = typing.get_args(hint)
        if value not in choices:
            raise ValueError(f"{where} must be one of {list(choices)}, got {value!r}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            if isinstance(value, str):  # YAML 1.1 reads 1e-4 (no dot) as a string
                raise type_error(where, value, "a number (YAML reads 1e-4 as text: write 1.0e-4)")
            raise type_error(where, value, "a number")
        if not math.isfinite(value):
            raise ValueError(f"{where} must be finite, got {value!r}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise type_error(where, value, "an integer")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise type_error(where, value, "true or false")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise type_error(where, value, "a string")
        return value
    if isinstance(hint, type):
        if not isinstance(value, hint):
            raise type_error(where, value, f"a {hint.__name__}")
        return value
    raise TypeError(f"unsupported field type {hint!r} for {where}")  # a bug here, not input


def checked(owner: str, name: str, value: Any, hint: Any) -> Any:
    """:func:`check_value` of field ``name`` of the dataclass called ``owner``."""
    return check_value(f"{owner}.{name}", value, hint)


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
