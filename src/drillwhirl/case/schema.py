"""A small typed schema for case tables: every field with its type, units and range.

Validation happens here, once, at the edge; everything below receives clean SI numbers.
Each failure is an :class:`~drillwhirl.errors.InputError` naming the dotted field, the
value and what is allowed (with units); unknown keys get a "did you mean" suggestion.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class Field:
    """One key of a table.

    kind: 'float', 'int', 'bool', 'str', 'floats' (list of length n), 'matrix' (n×n),
    'float_or_auto'.  Bounds: ``lo``/``hi`` with ``lo_open``/``hi_open``.
    """

    name: str
    kind: str
    units: str = ""
    doc: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple[str, ...] = ()
    default: Any = None
    required: bool = False

    def allowed(self) -> str:
        u = f" {self.units}" if self.units and self.units != "1" else ""
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {self.lo:g}{u}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {self.hi:g}{u}")
        rng = " and ".join(parts) if parts else f"any finite number{u}"
        if self.kind == "floats":
            return f"a list of finite numbers, each {rng}"
        if self.kind == "int":
            return f"an integer {rng}"
        if self.kind == "float_or_auto":
            return f"'auto' or a number {rng}"
        return f"a finite number {rng}" if parts else rng


def _in_range(f: Field, v: float) -> bool:
    if not math.isfinite(v):
        return False
    if f.lo is not None and (v <= f.lo if f.lo_open else v < f.lo):
        return False
    if f.hi is not None and (v >= f.hi if f.hi_open else v > f.hi):
        return False
    return True


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def check_keys(table: dict, fields: Sequence[Field] | Sequence[str], where: str) -> None:
    """Reject keys that are not in ``fields`` (with a close-match suggestion)."""
    names = [f.name if isinstance(f, Field) else f for f in fields]
    if not isinstance(table, dict):
        raise InputError(where, table, "a TOML table")
    for key in table:
        if key not in names:
            close = difflib.get_close_matches(str(key), names, n=1, cutoff=0.6)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise InputError(f"{where}.{key}", table[key], f"unknown key; {hint}allowed: {', '.join(names)}")


def value(table: dict, f: Field, where: str, n: int | None = None):
    """Validated value of field ``f`` in ``table`` (default if absent and not required)."""
    path = f"{where}.{f.name}" if where else f.name
    if f.name not in table:
        if f.required:
            raise InputError(path, None, f"required: {f.allowed()}")
        return f.default
    v = table[f.name]
    if f.kind == "bool":
        if not isinstance(v, bool):
            raise InputError(path, v, "true or false")
        return v
    if f.kind == "str":
        if not isinstance(v, str) or (f.choices and v not in f.choices):
            raise InputError(path, v, f.allowed() if f.choices else "a string")
        return v
    if f.kind == "int":
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not _in_range(f, float(v)):
            raise InputError(path, v, f.allowed())
        return int(v)
    if f.kind == "float_or_auto":
        if v == "auto":
            return None
        if not _is_number(v) or not _in_range(f, float(v)):
            raise InputError(path, v, f.allowed())
        return float(v)
    if f.kind == "float":
        if not _is_number(v) or not _in_range(f, float(v)):
            raise InputError(path, v, f.allowed())
        return float(v)
    if f.kind == "floats":
        if _is_number(v) and n is not None:
            v = [v] * n
        if not isinstance(v, (list, tuple)):
            raise InputError(path, v, f.allowed() + (f" (length {n})" if n is not None else ""))
        if n is not None and len(v) != n:
            raise InputError(path, v, f"a list of {n} numbers (one per disc); got {len(v)}")
        for k, x in enumerate(v):
            if not _is_number(x) or not _in_range(f, float(x)):
                raise InputError(f"{path}[{k}]", x, f.allowed().replace("a list of finite numbers, each ", "a finite number "))
        return np.asarray(v, dtype=float)
    if f.kind == "matrix":
        if not isinstance(v, (list, tuple)) or (n is not None and len(v) != n):
            raise InputError(path, v, f"a {n}×{n} matrix (list of {n} rows)" if n else "a square matrix")
        rows = []
        for k, row in enumerate(v):
            if not isinstance(row, (list, tuple)) or len(row) != len(v):
                raise InputError(f"{path}[{k}]", row, f"a row of {len(v)} numbers")
            for j, x in enumerate(row):
                if not _is_number(x) or not math.isfinite(float(x)):
                    raise InputError(f"{path}[{k}][{j}]", x, f"a finite number {f.units}")
            rows.append([float(x) for x in row])
        a = np.asarray(rows, dtype=float)
        check_stiffness_matrix(a, path, f.units)
        return a
    raise AssertionError(f.kind)


def check_stiffness_matrix(a: np.ndarray, path: str, units: str) -> None:
    """A stiffness matrix must be square, finite, symmetric and positive semi-definite."""
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise InputError(path, a.tolist(), "a square matrix")
    if not np.all(np.isfinite(a)):
        raise InputError(path, a.tolist(), f"finite entries ({units})")
    scale = max(1e-300, float(np.abs(a).max()))
    asym = np.abs(a - a.T).max()
    if asym > 1e-9 * scale:
        i, j = np.unravel_index(int(np.argmax(np.abs(a - a.T))), a.shape)
        raise InputError(f"{path}[{i}][{j}]", float(a[i, j]),
                         f"a symmetric matrix: entry [{j}][{i}] is {a[j, i]:g} {units}")
    w = np.linalg.eigvalsh(0.5 * (a + a.T))
    if w.min() < -1e-9 * scale:
        raise InputError(path, a.tolist(), f"a positive semi-definite matrix (smallest eigenvalue {w.min():g} {units})")
