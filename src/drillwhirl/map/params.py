"""The named parameters a map can vary against the rotary speed.

Each :class:`MapParameter` says how a value modifies the case: ``hook_load`` changes the
reduction of a drill-string case (a new five-stabiliser chain per hook load); every other
parameter modifies the disc chain of the case (for a string case, the chain reduced at the
case's or the given hook load).

====================  =======  ============================================================
name                  units    effect
====================  =======  ============================================================
hook_load             N        hook load of a string case (reduction at that load)
weight_on_bit         N        weight on bit of a BHA case (statics and reduction per value)
inclination           deg      hole inclination: the lateral force W_i sin(inclination) of
                               every disc (a BHA case: statics and reduction per value)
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

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from ..bha.settings import INCLINATION, Operation
from ..case.case import HOOK_LOAD
from ..contact.wall import ContactLaw
from ..errors import InputError
from ..model.chain import DiscChain
from ..schema import Option, did_you_mean, get_option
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
    option : Option
        Its declaration: SI unit, allowed range and meaning (the ``long_name`` of the map
        coordinate) -- the option of the model it changes (e.g. ``ContactLaw.friction``)
        or, for scale factors and the hook load, one declared here.
    apply : callable, optional
        ``apply(chain, value) -> chain``; None for ``hook_load``, ``weight_on_bit`` and
        ``inclination`` (a reduction or the case's disc weights per value:
        :mod:`drillwhirl.map.incline`).
    string_only, bha_only : bool
        Only meaningful for drill-string / BHA cases.
    """

    name: str
    option: Option
    apply: Callable[[DiscChain, float], DiscChain] | None = None
    string_only: bool = False
    bha_only: bool = False

    @property
    def units(self) -> str:
        return self.option.units

    @property
    def long_name(self) -> str:
        return self.option.doc

    def check(self, value: float, field: str) -> float:
        if not self.option.in_range(value):
            what = self.name.replace("_", " ")
            raise InputError(field, value, f"{'an' if what[0] in 'aeiou' else 'a'} {what} "
                                           f"{self.option.range_text() or 'finite'}")
        return float(value)


def _factor(doc: str) -> Option:
    return Option("float", "1", doc, lo=0.0)


PARAMETERS: dict[str, MapParameter] = {p.name: p for p in (
    MapParameter("hook_load", replace(HOOK_LOAD, doc="hook load"), string_only=True),
    MapParameter("weight_on_bit", replace(get_option(Operation, "weight_on_bit"), doc="weight on bit", default=None),
                 bha_only=True),
    MapParameter("inclination", replace(INCLINATION, doc="hole inclination from vertical")),
    MapParameter("unbalance", _factor("eccentric mass scale factor (m_i / m_i of the case)"),
                 apply=_scale("eccentric_mass")),
    MapParameter("friction", get_option(ContactLaw, "friction"), apply=_contact("friction")),
    MapParameter("contact_stiffness", get_option(ContactLaw, "stiffness"), apply=_contact("stiffness")),
    MapParameter("contact_damping", get_option(ContactLaw, "damping"), apply=_contact("damping")),
    MapParameter("slip_velocity", get_option(ContactLaw, "slip_velocity"), apply=_contact("slip_velocity")),
    MapParameter("clearance", replace(get_option(DiscChain, "clearance"), doc="radial clearance delta of every disc"),
                 apply=_clearance),
    MapParameter("lateral_damping", _factor("lateral damping scale factor (c_i / c_i of the case)"),
                 apply=_scale("lateral_damping")),
    MapParameter("torsional_damping", _factor("torsional damping scale factor (c_t,i / c_t,i of the case)"),
                 apply=_scale("torsional_damping")),
)}


def get_parameter(name: str, field: str = "--param") -> MapParameter:
    """The registered parameter ``name`` (InputError with the list otherwise)."""
    p = PARAMETERS.get(name)
    if p is None:
        raise InputError(field, name, f"{did_you_mean(name, PARAMETERS)}one of {', '.join(PARAMETERS)}")
    return p


def grid(start: float, stop: float, count: int) -> np.ndarray:
    """``count`` values from ``start`` to ``stop``, both included."""
    return np.array([start]) if count == 1 else np.linspace(start, stop, count)


def parse_values(param: MapParameter, text: str, field: str) -> np.ndarray:
    """Values of ``START:STOP:COUNT`` for ``param`` (plain numbers in its SI unit, or with a
    unit of the same dimension), checked against its range."""
    start, stop, count = parse_range(text, param.units, field)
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
