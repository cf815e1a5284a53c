"""Checks of aircraft files and options before any tracing: clear errors that name the fix.

A schema is a mapping section -> key -> :class:`Field`. :func:`check_document` walks a parsed TOML
document against it and raises :class:`InputError` naming the file, the field, the value and what
to do. Unknown keys are reported with the nearest valid name; implausible magnitudes get a units
hint.
"""

import difflib
import math
import warnings
from dataclasses import dataclass, field

import numpy as np


class InputError(ValueError):
    """Bad input: names the source, the field, the value and the fix."""

    def __init__(self, source: str, where: str, value, problem: str, fix: str):
        self.source, self.where, self.value = source, where, value
        self.problem, self.fix = problem, fix
        shown = _short(value)
        super().__init__(f"{source}: {where} = {shown}: {problem}; {fix}")


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True, eq=False)
class Field:
    """One key of an aircraft file."""

    kind: str  # "float", "array", "table", "str", "bool", "int"
    unit: str = ""
    lo: float | int | None = None  # inclusive bounds unless open_lo/open_hi
    hi: float | int | None = None
    open_lo: bool = False
    open_hi: bool = False
    required: bool = True
    default: object = None
    doc: str = ""
    plausible: tuple | None = None  # (low, high): outside, a units hint
    hint: str = ""  # what an implausible value probably means
    slip: tuple | None = None  # (below, unit, factor): 0 < max|x| < below looks like a value in that unit
    choices: tuple = field(default_factory=tuple)
    min_length: int = 0
    key: str = ""  # the file key (set by amphijax.parameters.param)
    scale: float = 1.0  # file unit -> SI factor
    static: bool = False  # a static field of its Module (switch or size)
    values: dict | None = None  # a "str" key mapped to another field value


def _bounds_text(f: Field) -> str:
    lo = "" if f.lo is None else ("(" if f.open_lo else "[") + f"{f.lo:g}"
    hi = "" if f.hi is None else f"{f.hi:g}" + (")" if f.open_hi else "]")
    if f.lo is not None and f.hi is not None:
        return f"{lo}, {hi}"
    if f.lo is not None:
        return (">" if f.open_lo else ">=") + f" {f.lo:g}"
    return ("<" if f.open_hi else "<=") + f" {f.hi:g}"


def _check_number(source, where, x, f: Field):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(source, where, x, f"expected a number{' in ' + f.unit if f.unit else ''}",
                         "write a plain number, e.g. 1.0")
    try:
        finite = math.isfinite(x)
    except OverflowError:  # an integer beyond the float range
        raise InputError(source, where, x, "too large for a number",
                         f"give a realistic value{' in ' + f.unit if f.unit else ''}") from None
    if not finite:
        raise InputError(source, where, x, "not a finite number", "replace NaN/inf by a real value")
    below = f.lo is not None and (x <= f.lo if f.open_lo else x < f.lo)
    above = f.hi is not None and (x >= f.hi if f.open_hi else x > f.hi)
    if below or above:
        hint = ""
        if f.plausible and f.hint and x > 0:  # a units slip cannot explain a sign or a zero
            hint = f" ({f.hint})"
        raise InputError(source, where, x, f"out of range {_bounds_text(f)} {f.unit}".rstrip(),
                         f"give a value in that range{hint}")
    if f.plausible and not (f.plausible[0] <= x <= f.plausible[1]):
        raise InputError(source, where, x,
                         f"implausible magnitude for {f.unit or 'this field'} "
                         f"(expected about {f.plausible[0]:g} to {f.plausible[1]:g})",
                         f"check the units: {f.hint}" if f.hint else "check the units")


class UnitsWarning(UserWarning):
    """A value inside its range whose magnitude looks like another unit (a likely units slip)."""


def _check_slip(source, where, value, f: Field):
    """Warn when every value is that small: 0 < max|x| < below (``Field.slip``) looks like
    ``unit``, and say what it would be in the file's unit. A warning, not an error: such values
    can be meant (a nearly flat bottom), but a deadrise of 0.38 is far more often radians."""
    below, unit, factor = f.slip
    m = float(np.max(np.abs(np.asarray(value, dtype=float)))) if np.size(value) else 0.0
    if 0.0 < m < below:
        x = np.asarray(value, dtype=float)
        shown = f"{float(x):g}" if x.ndim == 0 else f"max {m:g}"
        warnings.warn(f"{source}: {where} = {shown} {f.unit}: looks like {unit} "
                      f"({shown} {unit} = {m * factor:.4g} {f.unit}); if so, write it in {f.unit}",
                      UnitsWarning, stacklevel=3)


def check_value(source: str, where: str, x, f: Field):
    """Validate one value against its field; return it converted (floats, numpy arrays)."""
    value = _check_value(source, where, x, f)
    if f.slip is not None and f.kind in ("float", "array"):
        _check_slip(source, where, value, f)
    return value


def _check_value(source: str, where: str, x, f: Field):
    if f.kind == "float":
        _check_number(source, where, x, f)
        return float(x)
    if f.kind == "int":
        if isinstance(x, bool) or not isinstance(x, int):
            raise InputError(source, where, x, "expected an integer", "write a whole number")
        _check_number(source, where, x, f)
        return int(x)
    if f.kind == "bool":
        if not isinstance(x, bool):
            raise InputError(source, where, x, "expected true or false", "write true or false")
        return x
    if f.kind == "str":
        if not isinstance(x, str):
            raise InputError(source, where, x, "expected a string", 'write it in quotes, e.g. "name"')
        if f.choices and x not in f.choices:
            near = difflib.get_close_matches(x, f.choices, n=1)
            tip = f"did you mean {near[0]!r}?" if near else f"use one of {list(f.choices)}"
            raise InputError(source, where, x, f"not one of {list(f.choices)}", tip)
        return x
    if f.kind == "array":
        if not isinstance(x, list):
            raise InputError(source, where, x, "expected a list of numbers", "write [a, b, c, ...]")
        if len(x) < f.min_length:
            raise InputError(source, where, x, f"needs at least {f.min_length} values",
                             f"give {f.min_length} or more")
        for i, xi in enumerate(x):
            _check_number(source, f"{where}[{i}]", xi, f)
        return np.asarray(x, dtype=float)
    if f.kind == "table":
        if not isinstance(x, list) or not x:
            raise InputError(source, where, x, "expected a list of numbers or of rows",
                             "write [a, b, ...] (one column) or [[a, b], [c, d], ...] (a row per entry)")
        if all(isinstance(r, list) for r in x):
            width = len(x[0])
            for i, row in enumerate(x):
                if len(row) != width or width == 0:
                    raise InputError(source, f"{where}[{i}]", row, f"row of {len(row)} values, the first has {width}",
                                     "give every row the same number of values (one per column)")
                for j, xij in enumerate(row):
                    _check_number(source, f"{where}[{i}][{j}]", xij, f)
            return np.asarray(x, dtype=float)
        for i, xi in enumerate(x):
            _check_number(source, f"{where}[{i}]", xi, f)
        return np.asarray(x, dtype=float)
    raise AssertionError(f.kind)


def check_document(source: str, doc: dict, schema: dict[str, dict[str, Field]]) -> dict:
    """Validate a parsed TOML document; return {section: {key: value}} with defaults filled."""
    if not isinstance(doc, dict):
        raise InputError(source, "(file)", doc, "not a TOML table", "see the reference aircraft file")
    for section in doc:
        if section not in schema and not isinstance(doc[section], dict):  # a key above every [section]
            home = [name for name, fields in schema.items() if section in fields]
            tip = f"move it under [{home[0]}]" if home else f"put it under its section, one of {sorted(schema)}"
            raise InputError(source, section, doc[section], "a key above the first [section] header", tip)
        if section not in schema:
            near = difflib.get_close_matches(section, list(schema), n=1)
            tip = f"did you mean [{near[0]}]?" if near else f"valid sections: {sorted(schema)}"
            raise InputError(source, f"[{section}]", "...", "unknown section", tip)
    out = {}
    for section, fields in schema.items():
        table = doc.get(section, {})
        if not isinstance(table, dict):
            raise InputError(source, f"[{section}]", table, "expected a table", f"write [{section}] and keys below it")
        for key in table:
            if key not in fields:
                near = difflib.get_close_matches(key, list(fields), n=1, cutoff=0.5)
                tip = f"did you mean {near[0]!r}?" if near else f"valid keys: {sorted(fields)}"
                raise InputError(source, f"[{section}] {key}", table[key], "unknown key", tip)
        values = {}
        for key, f in fields.items():
            where = f"[{section}] {key}"
            if key not in table:
                if f.required:
                    raise InputError(source, where, "(missing)", "required field is missing",
                                     f"add `{key} = ...`{' [' + f.unit + ']' if f.unit else ''} to [{section}]"
                                     + (f" ({f.doc})" if f.doc else ""))
                values[key] = f.default
                continue
            values[key] = check_value(source, where, table[key], f)
        out[section] = values
    return out
