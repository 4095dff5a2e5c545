"""Checks shared by the option declarations: numbers, unknown keys, stiffness matrices."""
from __future__ import annotations

import difflib
from typing import Any, Iterable, Sequence

import numpy as np

from ..errors import InputError

__all__ = ["check_keys", "check_stiffness_matrix", "did_you_mean", "is_number"]


def is_number(v: Any) -> bool:
    """True for real numbers (int or float, NumPy included), False for bools."""
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def did_you_mean(word: str, allowed: Iterable[str]) -> str:
    """``"did you mean 'x'? "`` for the closest allowed word, or ``""``."""
    close = difflib.get_close_matches(str(word), list(allowed), n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}? " if close else ""


def check_keys(table: Any, allowed: Sequence[str], where: str) -> None:
    """Reject keys of ``table`` that are not ``allowed`` (with a close-match suggestion)."""
    if not isinstance(table, dict):
        raise InputError(where, table, "a TOML table")
    for key in table:
        if key not in allowed:
            raise InputError(f"{where}.{key}" if where else str(key), table[key],
                             f"unknown key; {did_you_mean(key, allowed)}allowed keys: {', '.join(allowed)}")


def check_stiffness_matrix(a: np.ndarray, path: str, units: str, definite: bool = True) -> None:
    """A stiffness matrix must be square, finite, symmetric and (``definite``) positive
    semi-definite."""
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
    if not definite:
        return
    w = np.linalg.eigvalsh(0.5 * (a + a.T)) if a.size else np.zeros(1)
    if w.min() < -1e-9 * scale:
        raise InputError(path, a.tolist(), f"a positive semi-definite matrix (smallest eigenvalue {w.min():g} {units})")
