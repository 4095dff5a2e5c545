"""The declaration of one option (:class:`Option`) and the dataclass field that carries it."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from ..errors import InputError
from ..units import to_si
from .checks import check_stiffness_matrix, did_you_mean, is_number

__all__ = ["KINDS", "REQUIRED", "Option", "choices", "get_option", "option", "options"]


class _Required:
    """Marker of an option without a default (it must be given)."""

    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED = _Required()

KINDS = ("float", "int", "bool", "choice", "str", "floats", "matrix", "symmetric", "names")


@dataclass(frozen=True)
class Option:
    """The declaration of one option.

    Attributes
    ----------
    kind : str
        ``float``, ``int``, ``bool``, ``choice`` (one of ``choices``), ``str``, ``floats``
        (one number per element, or one for all), ``matrix`` (square, symmetric, positive
        semi-definite), ``symmetric`` (square and symmetric; the owner checks definiteness),
        ``names`` (one string per element).
    units : str
        SI unit of the stored value ("" or "1": dimensionless).
    doc : str
        What the option means (shown in errors' context, docs and ``--help``).
    default : object
        The default; :data:`REQUIRED` marks a required option.  ``None`` means
        "not given" (a derived value is used, documented in ``doc``).
    key : str
        Name in case files and Datasets (default: the attribute name).
    lo, hi, lo_open, hi_open
        Allowed range (closed unless ``*_open``), in ``units``.
    choices : tuple of str
        Allowed values of a ``choice``.
    auto : bool
        The file value ``"auto"`` stands for ``None`` (e.g. an automatic time step).
    kind_defaults : tuple of (kind, value)
        Defaults that differ by case kind (``(("string", 1e8),)``), declared here as well.
    in_files : bool
        False for API-only options (not a case-file key).
    strings : bool
        A value may be a string with a unit (``"8.5 in"``), converted to ``units``; off for
        keys that carry their unit in the name (``length_m``), which take plain SI numbers.
    name : str
        The attribute name (set by :func:`options`).
    """

    kind: str
    units: str = ""
    doc: str = ""
    default: Any = REQUIRED
    key: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple[str, ...] = ()
    auto: bool = False
    kind_defaults: tuple[tuple[str, Any], ...] = ()
    in_files: bool = True
    strings: bool = False
    name: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:  # pragma: no cover - a programming error
            raise ValueError(f"unknown option kind {self.kind!r}")

    # ------------------------------------------------------------------ description
    @property
    def file_key(self) -> str:
        """The option's name in files (case tables, Dataset attributes)."""
        return self.key or self.name

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def default_for(self, case_kind: str | None = None) -> Any:
        """The default, or the kind's own default where one is declared."""
        return dict(self.kind_defaults).get(case_kind, self.default)

    def _unit_text(self) -> str:
        return f" {self.units}" if self.units and self.units != "1" else ""

    def range_text(self) -> str:
        u = self._unit_text()
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {self.lo:g}{u}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {self.hi:g}{u}")
        return " and ".join(parts)

    def allowed(self) -> str:
        """What is accepted, in words (the tail of every error message)."""
        if self.kind == "choice":
            return "one of " + ", ".join(self.choices) + f" (e.g. {self.choices[0]!r})"
        if self.kind == "bool":
            return "true or false"
        if self.kind == "str":
            return "a string"
        rng = self.range_text()
        if self.kind == "floats":
            return f"a list of finite numbers, each {rng or 'finite' + self._unit_text()}"
        if self.kind == "int":
            return f"an integer {rng}".rstrip()
        if self.auto:
            return f"'auto' or a number {rng}".rstrip()
        return f"a finite number {rng}" if rng else f"any finite number{self._unit_text()}"

    def in_range(self, v: float) -> bool:
        if not math.isfinite(v):
            return False
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        if self.hi is not None and (v >= self.hi if self.hi_open else v > self.hi):
            return False
        return True

    # ------------------------------------------------------------------ conversion
    def _number(self, v: Any, path: str, allowed: str) -> float:
        if isinstance(v, str) and self.strings:
            x = to_si(v, self.units, path)
        elif is_number(v):
            x = float(v)
        else:
            raise InputError(path, v, allowed)
        if not self.in_range(x):
            raise InputError(path, v, allowed)
        return x

    def convert(self, v: Any, path: str, n: int | None = None) -> Any:
        """``v`` (from a file or the API) as a validated value of this option.

        ``n`` is the number of elements of ``floats``/``names``/``matrix`` options (a
        single number then applies to every element).  Raises :class:`InputError`
        naming ``path``.
        """
        if v is None or (self.auto and isinstance(v, str) and v == "auto"):
            if self.default is None or self.auto:
                return None
            raise InputError(path, v, f"required: {self.allowed()}")
        k = self.kind
        if k == "bool":
            if not isinstance(v, (bool, np.bool_)):
                raise InputError(path, v, "true or false")
            return bool(v)
        if k == "choice":
            if not isinstance(v, str) or v not in self.choices:
                raise InputError(path, v, did_you_mean(str(v), self.choices) + self.allowed())
            return v
        if k == "str":
            if not isinstance(v, str):
                raise InputError(path, v, "a string")
            return v
        if k == "int":
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or not self.in_range(float(v)):
                raise InputError(path, v, self.allowed())
            return int(v)
        if k == "float":
            return self._number(v, path, self.allowed())
        if k == "floats":
            return self._floats(v, path, n)
        if k == "names":
            if isinstance(v, (list, tuple)) and len(v) == 0:
                return ()
            if not isinstance(v, (list, tuple)) or (n is not None and len(v) != n) \
                    or not all(isinstance(s, str) for s in v):
                raise InputError(path, v, f"a list of {n} strings" if n is not None else "a list of strings")
            return tuple(v)
        return self._matrix(v, path, n, definite=k == "matrix")

    def _floats(self, v: Any, path: str, n: int | None):
        one = self.allowed().replace("a list of finite numbers, each ", "a finite number ")
        scalar = is_number(v) or (isinstance(v, str) and self.strings)
        if scalar and n is None:
            return self._number(v, path, one)
        if scalar:
            v = [v] * n                                   # one value for every element
        if isinstance(v, np.ndarray):
            v = v.reshape(-1).tolist()
        if not isinstance(v, (list, tuple)):
            raise InputError(path, v, self.allowed() + (f" (length {n})" if n is not None else ""))
        if n is not None and len(v) != n:
            raise InputError(path, v, f"a list of {n} numbers (one per disc); got {len(v)}")
        return np.array([self._number(x, f"{path}[{i}]", one) for i, x in enumerate(v)], dtype=float)

    def _matrix(self, v: Any, path: str, n: int | None, definite: bool = True) -> np.ndarray:
        if isinstance(v, np.ndarray):
            v = v.tolist()
        if not isinstance(v, (list, tuple)) or (n is not None and len(v) != n):
            raise InputError(path, v, f"a {n}×{n} matrix (list of {n} rows)" if n else "a square matrix")
        rows = []
        for i, row in enumerate(v):
            if not isinstance(row, (list, tuple)) or len(row) != len(v):
                raise InputError(f"{path}[{i}]", row, f"a row of {len(v)} numbers")
            for j, x in enumerate(row):
                if not is_number(x) or not math.isfinite(float(x)):
                    raise InputError(f"{path}[{i}][{j}]", x, f"a finite number {self.units}")
            rows.append([float(x) for x in row])
        a = np.asarray(rows, dtype=float).reshape(len(rows), len(rows))
        check_stiffness_matrix(a, path, self.units, definite)
        return a


def option(kind: str, units: str = "", doc: str = "", *, default: Any = REQUIRED, **kw) -> Any:
    """A dataclass field declared by an :class:`Option` (see the module docstring).

    The field's default is the option's default; mutable defaults (arrays) are not
    allowed -- use ``None`` and derive the value in ``__post_init__``.
    """
    opt = Option(kind, units, doc, default=default, **kw)
    if default is REQUIRED:
        return field(metadata={"option": opt})
    return field(default=default, metadata={"option": opt})


def options(cls_or_obj) -> tuple[Option, ...]:
    """The declared options of a dataclass (class or instance), in field order."""
    cls = cls_or_obj if isinstance(cls_or_obj, type) else type(cls_or_obj)
    cached = cls.__dict__.get("_options_cache")
    if cached is None:
        cached = tuple(replace(f.metadata["option"], name=f.name) for f in fields(cls) if "option" in f.metadata)
        setattr(cls, "_options_cache", cached)
    return cached


def get_option(cls, name: str) -> Option:
    """The option of attribute (or file key) ``name`` of ``cls``."""
    for o in options(cls):
        if name in (o.name, o.file_key):
            return o
    raise KeyError(name)


def choices(cls, name: str) -> tuple[str, ...]:
    """The allowed values of a ``choice`` option (for CLI choices)."""
    return get_option(cls, name).choices
