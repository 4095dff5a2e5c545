"""Unit handling at the edge (CLI, case files).

Inside drillwhirl everything is SI (m, kg, s, N, rad) and speeds/frequencies are Hz.
At the command line a user may write ``3.5MN``, ``800kN``, ``24rpm`` or ``0.4Hz``;
these helpers turn such strings into SI floats or raise :class:`InputError` naming the
option and the accepted units.
"""
from __future__ import annotations

import math
import re

from .errors import InputError

_FORCE = {"": 1.0, "n": 1.0, "kn": 1e3, "mn": 1e6}
_SPEED = {"": 1.0, "hz": 1.0, "rpm": 1.0 / 60.0}
_TIME = {"": 1.0, "s": 1.0, "min": 60.0, "h": 3600.0}
_KINDS = {
    "force": (_FORCE, "N, kN or MN (e.g. 3.5MN, 800kN, 2e6)"),
    "speed": (_SPEED, "Hz or rpm (e.g. 0.25, 0.25Hz, 15rpm)"),
    "time": (_TIME, "s, min or h (e.g. 500, 500s)"),
}
_NUM = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z]*)\s*$")


def parse_quantity(text: str | float, kind: str, field: str) -> float:
    """Parse ``text`` as a quantity of ``kind`` ('force', 'speed', 'time') into SI.

    Returns the value in N, Hz or s.  Raises :class:`InputError` for an unknown unit
    or a non-finite number.
    """
    table, allowed = _KINDS[kind]
    if isinstance(text, (int, float)):
        value = float(text)
    else:
        m = _NUM.match(str(text))
        if not m:
            raise InputError(field, text, f"a number with an optional unit: {allowed}")
        unit = m.group(2).lower()
        if unit not in table:
            raise InputError(field, text, f"unknown unit {m.group(2)!r}; use {allowed}")
        value = float(m.group(1)) * table[unit]
    if not math.isfinite(value):
        raise InputError(field, text, f"a finite number in {allowed}")
    return value


def parse_range(text: str, kind: str, field: str) -> tuple[float, float, int]:
    """Parse ``START:STOP:COUNT`` (endpoints inclusive) into SI floats and a count >= 1."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise InputError(field, text, "START:STOP:COUNT, e.g. 1MN:3MN:20")
    start = parse_quantity(parts[0], kind, field + " (start)")
    stop = parse_quantity(parts[1], kind, field + " (stop)")
    try:
        count = int(parts[2])
    except ValueError:
        raise InputError(field, text, "COUNT must be an integer >= 1") from None
    if count < 1:
        raise InputError(field, text, "COUNT must be an integer >= 1")
    if count > 1 and not stop > start:
        raise InputError(field, text, "STOP must be greater than START")
    return start, stop, count
