r"""Values of the BHA case file: SI numbers or strings with a unit, read the same way everywhere.

Every dimensional key of a BHA case (and the BHA command-line options) takes a plain
number in SI -- angles in degrees, the field's habit -- or a string with a unit in field or
SI units ("8.5 in", "30ft", "102 lbm/ft", "10 ppg", "1.2 sg", "25 klbf", "2.5deg"),
converted by pint through :func:`drillwhirl.units.to_si` (the oilfield units are defined
there, once).

**Rounding.** Every dimensional value -- converted from a unit or given as a plain number --
is rounded to 15 significant digits (a double holds 15.95): pint's chain of factors leaves
the last bit to chance (``"8.5 in"`` -> 0.21589999999999998), and the low bending
frequencies of a long finely meshed assembly amplify a one-bit change of its data to ~1e-8
(the assembled stiffness is conditioned like :math:`(L/l)^4`).  After rounding, ``"8.5 in"``
and ``0.2159`` (or ``0.21589999999999998``) are the same number, and a BHA written in field
units and the same BHA written in SI give the same results to the last bit.

**Linear weight.** The field's "ppf" is a mass per length (lbm/ft); some tables give a
weight per length (lbf/ft, N/m).  :func:`linear_mass` accepts either, by dimension: a
weight per length is divided by standard gravity :math:`g_n = 9.80665` m/s² (the
definition of lbf, so "102 lbf/ft" is exactly "102 lbm/ft").  A plain number is kg/m.
"""
from __future__ import annotations

import math
from typing import Any

from ..errors import InputError
from ..schema import Validated, options
from ..units import describe, to_si

__all__ = ["G_N", "SIGNIFICANT_DIGITS", "round_si", "quantity", "linear_mass", "FieldUnits"]

#: Standard gravity (m/s²): weights of the BHA are mass × g_n.
G_N = 9.80665
#: Significant digits a converted value is rounded to.
SIGNIFICANT_DIGITS = 15


def round_si(x: float) -> float:
    """``x`` rounded to :data:`SIGNIFICANT_DIGITS` significant digits."""
    return float(f"{x:.{SIGNIFICANT_DIGITS}g}") if math.isfinite(x) and x != 0.0 else x


def quantity(value: Any, units: str, field: str) -> float:
    """``value`` (a number in ``units``, or a string with a unit) in ``units``, rounded
    (see the module docstring); :class:`InputError` naming ``field`` otherwise."""
    return round_si(to_si(value, units, field))


def linear_mass(value: Any, field: str) -> float:
    """A linear weight as a mass per length (kg/m): a mass per length, or a weight per
    length divided by :data:`G_N` (see the module docstring)."""
    try:
        return quantity(value, "kg/m", field)
    except InputError:
        pass
    try:
        return round_si(quantity(value, "N/m", field) / G_N)
    except InputError:
        raise InputError(field, value, describe("kg/m or N/m")) from None


class FieldUnits(Validated):
    """Mixin: options declared with ``strings=True`` convert their values with
    :func:`quantity` (strings with a unit and plain numbers alike, rounded) before the
    schema's checks; ``linear_weight`` with :func:`linear_mass`."""

    def __post_init__(self) -> None:
        where = self._where()
        for o in options(self):
            v = getattr(self, o.name)
            if not o.strings or v is None or isinstance(v, bool) or not isinstance(v, (str, int, float)):
                continue
            path = f"{where}.{o.file_key}" if where else o.file_key
            x = linear_mass(v, path) if o.name == "linear_weight" else quantity(v, o.units, path)
            if not o.in_range(x):
                raise InputError(path, v, o.allowed())
            object.__setattr__(self, o.name, x)
        super().__post_init__()
