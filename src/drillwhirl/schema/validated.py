"""Frozen dataclasses validated by their option declarations, read from case-file tables."""
from __future__ import annotations

import contextlib
import contextvars
from typing import Any, ClassVar, Sequence

import numpy as np

from .checks import check_keys
from .option import options

__all__ = ["Validated"]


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
            if o.kind in ("floats", "names", "matrix", "symmetric"):
                continue
            object.__setattr__(self, o.name, o.convert(getattr(self, o.name), _path(where, o.file_key)))
        n = self._count()
        for o in options(self):
            if o.kind in ("floats", "names", "matrix", "symmetric"):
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
