"""Options declared once: unit, range, default and doc, read from files and the API alike.

An option is a field of a frozen dataclass declared with :func:`option`; the declaration
(an :class:`Option` in the field's metadata) is the only place that states its kind, SI
unit, allowed range, default, the key it has in a case file and its documentation.  The
dataclass default *is* the declared default, :meth:`Validated.from_table` reads a case-file
table through the same declarations, the CLI takes its choices from :func:`choices`, and
:meth:`Validated.__post_init__` validates values passed through the API with the same
rules.  So a default, a range or a list of choices cannot drift between the API, the case
files and the command line.

Naming: the attribute is the quantity's name in code (``slip_velocity``); its ``key`` is
the name in files -- case-file tables and Dataset attributes -- where the SI unit is
written into the name (``slip_velocity_m_per_s``) and a plain SI number is expected.
Options declared with ``strings=True`` (keys without a unit suffix, as in BHA cases) take
either a plain SI number or a string with a unit (``"8.5 in"``), converted by
:mod:`drillwhirl.units`.

Every failure is an :class:`~drillwhirl.errors.InputError` that names the dotted field
(``contact.slip_velocity_m_per_s``), the value and what is allowed, with units; unknown
keys get a "did you mean" suggestion.
"""
from __future__ import annotations

import contextlib
import contextvars
import difflib
import math
from dataclasses import dataclass, field, fields, replace
from typing import Any, ClassVar, Iterable, Sequence

import numpy as np

from .errors import InputError
from .units import to_si

__all__ = ["REQUIRED", "Option", "option", "options", "get_option", "choices", "Validated", "check_keys",
           "check_stiffness_matrix", "did_you_mean", "is_number"]

class _Required:
    """Marker of an option without a default (it must be given)."""

    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED = _Required()

KINDS = ("float", "int", "bool", "choice", "str", "floats", "matrix", "names")


def is_number(v: Any) -> bool:
    """True for real numbers (int or float, NumPy included), False for bools."""
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def did_you_mean(word: str, allowed: Iterable[str]) -> str:
    """``"did you mean 'x'? "`` for the closest allowed word, or ``""``."""
    close = difflib.get_close_matches(str(word), list(allowed), n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}? " if close else ""


@dataclass(frozen=True)
class Option:
    """The declaration of one option.

    Attributes
    ----------
    kind : str
        ``float``, ``int``, ``bool``, ``choice`` (one of ``choices``), ``str``, ``floats``
        (one number per element, or one for all), ``matrix`` (square, symmetric, positive
        semi-definite), ``names`` (one string per element).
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
        return self._matrix(v, path, n)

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

    def _matrix(self, v: Any, path: str, n: int | None) -> np.ndarray:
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
        check_stiffness_matrix(a, path, self.units)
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


def check_keys(table: Any, allowed: Sequence[str], where: str) -> None:
    """Reject keys of ``table`` that are not ``allowed`` (with a close-match suggestion)."""
    if not isinstance(table, dict):
        raise InputError(where, table, "a TOML table")
    for key in table:
        if key not in allowed:
            raise InputError(f"{where}.{key}" if where else str(key), table[key],
                             f"unknown key; {did_you_mean(key, allowed)}allowed keys: {', '.join(allowed)}")


def check_stiffness_matrix(a: np.ndarray, path: str, units: str) -> None:
    """A stiffness matrix must be square, finite, symmetric and positive semi-definite."""
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise InputError(path, a.tolist(), "a square matrix")
    if not np.all(np.isfinite(a)):
        raise InputError(path, a.tolist(), f"finite entries ({units})")
    scale = max(1e-300, float(np.abs(a).max())) if a.size else 1.0
    asym = np.abs(a - a.T).max() if a.size else 0.0
    if asym > 1e-9 * scale:
        i, j = np.unravel_index(int(np.argmax(np.abs(a - a.T))), a.shape)
        raise InputError(f"{path}[{i}][{j}]", float(a[i, j]),
                         f"a symmetric matrix: entry [{j}][{i}] is {a[j, i]:g} {units}")
    w = np.linalg.eigvalsh(0.5 * (a + a.T)) if a.size else np.zeros(1)
    if w.min() < -1e-9 * scale:
        raise InputError(path, a.tolist(), f"a positive semi-definite matrix (smallest eigenvalue {w.min():g} {units})")


_WHERE: contextvars.ContextVar[str | None] = contextvars.ContextVar("drillwhirl_schema_where", default=None)


@contextlib.contextmanager
def _reading(where: str):
    token = _WHERE.set(where)
    try:
        yield
    finally:
        _WHERE.reset(token)


class Validated:
    """Mixin of frozen dataclasses whose fields are declared with :func:`option`.

    ``__post_init__`` converts and validates every declared field (so the API is held to
    the rules of the case files); subclasses add cross-field checks in :meth:`_check`
    and give the number of elements of per-element options in :meth:`_count`.
    ``TABLE`` is the name of the case-file table (the prefix of error paths).
    """

    TABLE: ClassVar[str] = ""

    def _count(self) -> int | None:
        """Number of elements of ``floats``/``names``/``matrix`` options (None: free)."""
        return None

    def _check(self, where: str) -> None:
        """Cross-field checks (after every field is converted)."""

    def _where(self) -> str:
        """Prefix of error paths: the table being read, else :meth:`_api_where`."""
        return _WHERE.get() or self._api_where()

    def _api_where(self) -> str:
        """Prefix of error paths for values passed through the API (default ``TABLE``)."""
        return self.TABLE

    def __post_init__(self) -> None:
        where = self._where()
        for o in options(self):
            if o.kind in ("floats", "names", "matrix"):
                continue
            object.__setattr__(self, o.name, o.convert(getattr(self, o.name), _path(where, o.file_key)))
        n = self._count()
        for o in options(self):
            if o.kind in ("floats", "names", "matrix"):
                object.__setattr__(self, o.name, o.convert(getattr(self, o.name), _path(where, o.file_key), n))
        self._check(where)

    @classmethod
    def file_keys(cls) -> tuple[str, ...]:
        """The keys of the case-file table (API-only options left out)."""
        return tuple(o.file_key for o in options(cls) if o.in_files)

    @classmethod
    def values_from_table(cls, table: Any, where: str | None = None, case_kind: str | None = None,
                          extra_keys: Sequence[str] = ()) -> dict:
        """Attribute values read from a case-file ``table`` (keys checked; absent keys take
        the declared default, or the ``case_kind``'s default where one is declared)."""
        where = cls.TABLE if where is None else where
        check_keys(table, tuple(cls.file_keys()) + tuple(extra_keys), where)
        out = {}
        for o in options(cls):
            if not o.in_files:
                continue
            if o.file_key in table:
                out[o.name] = table[o.file_key]
            elif o.required:
                out[o.name] = None            # "required" is reported by the conversion
            elif case_kind is not None and case_kind in dict(o.kind_defaults):
                out[o.name] = o.default_for(case_kind)
        return out

    @classmethod
    def from_table(cls, table: Any, where: str | None = None, case_kind: str | None = None, **extra):
        """An instance from a case-file table (see :meth:`values_from_table`); errors name
        ``where.key``."""
        where = cls.TABLE if where is None else where
        vals = cls.values_from_table({} if table is None else table, where, case_kind)
        with _reading(where):
            return cls(**{**vals, **extra})

    def to_table(self) -> dict:
        """The case-file table of this instance (inverse of :meth:`from_table`; None left out)."""
        out = {}
        for o in options(self):
            v = getattr(self, o.name)
            if v is None or not o.in_files:
                continue
            if isinstance(v, np.ndarray):
                v = v.tolist()
            elif isinstance(v, tuple):
                v = list(v)
            out[o.file_key] = v
        return out


def _path(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key
