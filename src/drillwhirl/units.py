"""Units at the edge (command line, case files), with pint; the oilfield units defined once.

Inside drillwhirl everything is SI (m, kg, s, N, rad) and rotary speeds and frequencies are
in Hz (revolutions or cycles per second); angles that a user types are in degrees.  At the
edge a value is either a plain number -- already in the SI unit of the field (degrees for
angles) -- or a string with a unit, in SI or field units: ``"8.5 in"``, ``"30ft"``,
``"102 lbm/ft"``, ``"10 ppg"``, ``"1.2 sg"``, ``"25 klbf"``, ``"5000 ft*lbf"``,
``"2.5deg"``, ``"120 rpm"``, ``"3.5MN"``.  :func:`to_si` converts such a value to the
field's unit or raises :class:`~drillwhirl.errors.InputError` naming the field, the value
and what is allowed (an unknown unit, or a unit of the wrong dimension).

The registry is pint's default one plus :data:`OILFIELD_DEFINITIONS`, the only place where
field units are defined.  One of them replaces a pint default on purpose: pint counts a
revolution as 2π rad and a hertz as 1/s, so it would convert 60 rpm to 2π Hz; drillwhirl's
rotary speeds are revolutions per second, so 1 rpm = 1/60 Hz.

pint is imported on the first string with a unit; plain numbers never touch it.
"""
from __future__ import annotations

import functools
import logging
import math

from .errors import InputError

__all__ = ["INCH_M", "KLBF_N", "OILFIELD_DEFINITIONS", "registry", "to_si", "parse_quantity", "parse_range", "describe"]

#: Field units, each an exact definition (see PHYSICS.md: 1 lbm = 0.45359237 kg, 1 US gallon
#: = 231 in³, so 1 ppg = 119.826427 kg/m³; 1 sg = 1000 kg/m³; 1 lbf = 4.4482216152605 N is
#: pint's own ``force_pound``; klbf is the SI prefix k on lbf, and ``kip`` = 1000 lbf).
OILFIELD_DEFINITIONS = (
    "revolutions_per_minute = hertz / 60 = rpm",        # rotary speed: 1 rpm = 1/60 rev/s
    "pound_mass = pound = lbm",                          # mass: 0.45359237 kg
    "pounds_per_gallon = pound / gallon = ppg",          # mud weight, lbm per US gallon
    "pounds_per_foot = pound / foot = ppf",              # nominal weight of tubulars, lbm per ft
    "specific_gravity = 1000 * kilogram / meter ** 3 = sg",  # density against water
)

#: Display factors for plain numbers (exact; the same values as the registry's): 1 in [m]
#: and 1 klbf [N].  For printing and axis labels only; input goes through :func:`to_si`.
INCH_M = 0.0254
KLBF_N = 4448.2216152605

#: Examples shown in error messages, by the SI unit of the field.
_EXAMPLES = {
    "m": "a length in m, in or ft (e.g. 0.2159, 8.5 in, 30 ft)",
    "N": "a force in N, kN, MN, lbf or klbf (e.g. 3.5MN, 25 klbf)",
    "Hz": "a rotary speed or frequency in Hz or rpm (e.g. 0.25, 0.25 Hz, 120 rpm)",
    "s": "a time in s, min or h (e.g. 500, 500 s, 2 min)",
    "kg/m^3": "a density in kg/m^3, ppg, sg or g/cm^3 (e.g. 1200, 10 ppg, 1.2 sg)",
    "kg/m": "a mass per length in kg/m or lbm/ft (e.g. 151.8, 102 lbm/ft)",
    "kg/m or N/m": "a mass per length in kg/m, lbm/ft or ppf (e.g. 151.8, 102 lbm/ft, 102 ppf) or a weight per "
                   "length in N/m or lbf/ft (e.g. 1489 N/m, 102 lbf/ft; divided by g = 9.80665 m/s^2)",
    "N/m": "a weight per length or stiffness in N/m or lbf/ft (e.g. 1489, 102 lbf/ft)",
    "Pa": "a pressure or modulus in Pa, GPa or psi (e.g. 207e9, 207 GPa, 30e6 psi)",
    "kg": "a mass in kg or lbm (e.g. 1000, 2200 lbm)",
    "N m": "a torque in N m or ft*lbf (e.g. 6780, 5000 ft*lbf)",
    "deg": "an angle in degrees or rad (e.g. 30, 2.5 deg, 0.1 rad)",
    "m/s": "a speed in m/s (e.g. 0.01, 1 cm/s)",
}


@functools.lru_cache(maxsize=1)
def registry():
    """The unit registry: pint's defaults plus :data:`OILFIELD_DEFINITIONS` (built once)."""
    import pint  # imported on the first unit string: plain numbers never pay for pint

    log = logging.getLogger("pint")
    level = log.level
    log.setLevel(logging.ERROR)      # the rpm redefinition is deliberate
    try:
        ureg = pint.UnitRegistry(on_redefinition="ignore")
        for line in OILFIELD_DEFINITIONS:
            ureg.define(line)
    finally:
        log.setLevel(level)
    return ureg


def describe(units: str) -> str:
    """What a value of a field in ``units`` may look like (for error messages)."""
    return _EXAMPLES.get(units, f"a number in {units}" if units and units != "1" else "a number")


def _pint_units(units: str) -> str:
    return {"1": "dimensionless", "": "dimensionless", "N m": "N*m", "kg m^2": "kg*m**2"}.get(units, units)


def to_si(value: str | float, units: str, field: str) -> float:
    """``value`` in the unit ``units`` of field ``field``.

    A plain number (or numeric string) is taken to be in ``units`` already; a string with
    a unit is converted by pint.  Raises :class:`InputError` for an unknown unit, a unit of
    another dimension or a non-finite number.
    """
    if isinstance(value, bool):
        raise InputError(field, value, describe(units))
    if isinstance(value, (int, float)):
        v = float(value)
    else:
        text = str(value).strip()
        try:
            v = float(text)           # plain numbers, 'nan' and 'inf' included
        except ValueError:
            v = _convert(text, units, field, value)
    if not math.isfinite(v):
        raise InputError(field, value, f"a finite number: {describe(units)}")
    return v


def _convert(text: str, units: str, field: str, raw) -> float:
    import pint  # see registry()

    ureg = registry()
    try:
        q = ureg.Quantity(text)
    except (pint.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError, TypeError,
            ValueError, SyntaxError, KeyError) as exc:
        unit = getattr(exc, "unit_names", None)
        what = f"unknown unit {unit[0] if isinstance(unit, (list, tuple)) and unit else unit!r}; " if unit else \
            "a number with an optional unit; "
        if isinstance(exc, pint.UndefinedUnitError):
            names = exc.unit_names if isinstance(exc.unit_names, (list, tuple)) else [exc.unit_names]
            what = f"unknown unit {names[0]!r}; "
        raise InputError(field, raw, what + f"use {describe(units)}") from None
    if isinstance(q, (int, float)):          # "2 * 3" and the like
        return float(q)
    try:
        return float(q.to(_pint_units(units)).magnitude)
    except pint.DimensionalityError:
        raise InputError(field, raw, f"{describe(units)}; {q.units:~} is a unit of another dimension") from None


# ---------------------------------------------------------------------------- CLI helpers
_KIND_UNITS = {"force": "N", "speed": "Hz", "time": "s", "length": "m", "density": "kg/m^3", "angle": "deg"}


def parse_quantity(text: str | float, kind: str, field: str) -> float:
    """Parse a command-line quantity of ``kind`` (``force``, ``speed``, ``time``, ``length``,
    ``density``, ``angle``) into its SI unit (N, Hz, s, m, kg/m³; degrees for angles)."""
    return to_si(text, _KIND_UNITS.get(kind, kind), field)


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
