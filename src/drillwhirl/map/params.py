"""The named parameters a map can vary against the rotary speed.

Each :class:`MapParameter` says how a value modifies the case: ``hook_load`` changes the
reduction of a drill-string case (a new five-stabiliser chain per hook load); every other
parameter modifies the disc chain of the case (for a string case, the chain reduced at the
case's or the given hook load).

====================  =======  ============================================================
name                  units    effect
====================  =======  ============================================================
hook_load             N        hook load of a string case (reduction at that load)
unbalance             1        scale factor on every eccentric mass m_i (m e and M + m move)
friction              1        wall friction coefficient μ_d
contact_stiffness     N/m      wall penalty stiffness k_s
contact_damping       N s/m    wall dashpot c_s
slip_velocity         m/s      tanh regularisation speed V_0 of the friction law
clearance             m        radial clearance δ of every disc
lateral_damping       1        scale factor on every lateral damping c_i
torsional_damping     1        scale factor on every torsional damping c_t,i
====================  =======  ============================================================
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import InputError
from ..model.chain import DiscChain
from ..units import parse_quantity, parse_range


def _scale(field: str) -> Callable[[DiscChain, float], DiscChain]:
    def apply(chain: DiscChain, v: float) -> DiscChain:
        return chain.with_(**{field: np.asarray(getattr(chain, field), dtype=float) * v})
    return apply


def _contact(field: str) -> Callable[[DiscChain, float], DiscChain]:
    def apply(chain: DiscChain, v: float) -> DiscChain:
        return chain.with_contact(**{field: float(v)})
    return apply


def _clearance(chain: DiscChain, v: float) -> DiscChain:
    return chain.with_(clearance=np.full(chain.n, float(v)))


@dataclass(frozen=True)
class MapParameter:
    """A parameter a map can vary.

    Attributes
    ----------
    name : str
        Name on the command line (``--param NAME=...``) and of the map dimension.
    units : str
        SI units of the values.
    long_name : str
        Description (the ``long_name`` of the map coordinate).
    lo : float
        Smallest allowed value (``lo_open``: excluded).
    hi : float, optional
        Largest allowed value.
    apply : callable, optional
        ``apply(chain, value) -> chain``; None for ``hook_load`` (handled by the reduction).
    quantity : str, optional
        Unit kind of :func:`drillwhirl.units.parse_quantity` ('force'); None: a plain number.
    string_only : bool
        Only meaningful for drill-string cases.
    """

    name: str
    units: str
    long_name: str
    lo: float
    lo_open: bool = False
    hi: float | None = None
    apply: Callable[[DiscChain, float], DiscChain] | None = None
    quantity: str | None = None
    string_only: bool = False

    def allowed(self) -> str:
        u = "" if self.units == "1" else f" {self.units}"
        rng = f"{'>' if self.lo_open else '>='} {self.lo:g}{u}"
        if self.hi is not None:
            rng += f" and <= {self.hi:g}{u}"
        return rng

    def check(self, value: float, field: str) -> float:
        ok = math.isfinite(value) and (value > self.lo if self.lo_open else value >= self.lo)
        if ok and self.hi is not None:
            ok = value <= self.hi
        if not ok:
            raise InputError(field, value, f"a {self.name} {self.allowed()}")
        return float(value)


PARAMETERS: dict[str, MapParameter] = {p.name: p for p in (
    MapParameter("hook_load", "N", "hook load", lo=-math.inf, quantity="force", string_only=True),
    MapParameter("unbalance", "1", "eccentric mass scale factor (m_i / m_i of the case)", lo=0.0,
                 apply=_scale("eccentric_mass")),
    MapParameter("friction", "1", "wall friction coefficient mu_d", lo=0.0, hi=5.0, apply=_contact("friction")),
    MapParameter("contact_stiffness", "N/m", "wall penalty stiffness k_s", lo=0.0, lo_open=True,
                 apply=_contact("stiffness")),
    MapParameter("contact_damping", "N s/m", "wall dashpot c_s", lo=0.0, apply=_contact("damping")),
    MapParameter("slip_velocity", "m/s", "friction regularisation speed V_0", lo=0.0, lo_open=True,
                 apply=_contact("slip_velocity")),
    MapParameter("clearance", "m", "radial clearance delta of every disc", lo=0.0, lo_open=True, apply=_clearance),
    MapParameter("lateral_damping", "1", "lateral damping scale factor (c_i / c_i of the case)", lo=0.0,
                 apply=_scale("lateral_damping")),
    MapParameter("torsional_damping", "1", "torsional damping scale factor (c_t,i / c_t,i of the case)", lo=0.0,
                 apply=_scale("torsional_damping")),
)}


def get_parameter(name: str, field: str = "--param") -> MapParameter:
    """The registered parameter ``name`` (InputError with the list otherwise)."""
    p = PARAMETERS.get(name)
    if p is None:
        import difflib

        close = difflib.get_close_matches(name, list(PARAMETERS), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise InputError(field, name, f"{hint}one of {', '.join(PARAMETERS)}")
    return p


def grid(start: float, stop: float, count: int) -> np.ndarray:
    """``count`` values from ``start`` to ``stop``, both included."""
    return np.array([start]) if count == 1 else np.linspace(start, stop, count)


def parse_values(param: MapParameter, text: str, field: str) -> np.ndarray:
    """Values of ``START:STOP:COUNT`` for ``param`` (units per the parameter), checked."""
    if param.quantity is not None:
        start, stop, count = parse_range(text, param.quantity, field)
    else:
        parts = str(text).split(":")
        if len(parts) != 3:
            raise InputError(field, text, f"START:STOP:COUNT for {param.name} ({param.units}), e.g. 0.5:2:4")
        try:
            start, stop = float(parts[0]), float(parts[1])
        except ValueError:
            raise InputError(field, text, f"START and STOP must be numbers in {param.units}") from None
        try:
            count = int(parts[2])
        except ValueError:
            raise InputError(field, text, "COUNT must be an integer >= 1") from None
        if count < 1:
            raise InputError(field, text, "COUNT must be an integer >= 1")
        if not (math.isfinite(start) and math.isfinite(stop)):
            raise InputError(field, text, "finite START and STOP")
        if count > 1 and not stop > start:
            raise InputError(field, text, "STOP must be greater than START")
    values = grid(start, stop, count)
    for v in values:
        param.check(float(v), field)
    return values


def parse_param_option(text: str, field: str = "--param") -> tuple[MapParameter, np.ndarray]:
    """``NAME=START:STOP:COUNT`` → (parameter, values)."""
    if "=" not in str(text):
        raise InputError(field, text, f"NAME=START:STOP:COUNT with NAME one of {', '.join(PARAMETERS)}")
    name, rng = str(text).split("=", 1)
    p = get_parameter(name.strip(), field)
    return p, parse_values(p, rng.strip(), field)


def parse_speeds(text: str, field: str = "--speeds") -> np.ndarray:
    """Rotary speeds [Hz] of ``START:STOP:COUNT`` (Hz or rpm), all > 0."""
    start, stop, count = parse_range(text, "speed", field)
    if not start > 0:
        raise InputError(field, text, "speeds > 0 Hz (a map cell holds a constant drive speed)")
    return grid(start, stop, count)


def parse_time(text: str, field: str) -> float:
    v = parse_quantity(text, "time", field)
    if not v > 0:
        raise InputError(field, text, "a duration > 0 s")
    return v
