"""The hole, the operating point and the model choices of a BHA case: ``[well]``,
``[operation]`` and ``[model]`` (every option declared once, here)."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import InputError
from ..schema import Option, option
from .fields import FieldUnits

__all__ = ["BIT_CONDITIONS", "TOP_CONDITIONS", "STABILISER_CONVENTIONS", "INCLINATION", "HoleInclination", "Well",
           "Operation", "ModelSettings"]

#: ``[well] inclination``: declared once for BHA, disc-chain and drill-string cases (and the
#: map parameter ``inclination``).
INCLINATION = Option("float", "deg", "hole inclination from vertical (0 = vertical, 90 = horizontal); a plain "
                     "number is in degrees", default=0.0, lo=0.0, hi=90.0, strings=True, key="inclination")


def _declared(opt: Option):
    """A dataclass field carrying the declaration ``opt``."""
    return field(default=opt.default, metadata={"option": opt})

#: Lateral condition at the bit: pinned (w = 0) or clamped (w = 0, θ = 0).
BIT_CONDITIONS = ("pinned", "clamped")
#: Lateral condition at the top of the listed components.
TOP_CONDITIONS = ("pinned", "clamped", "free")
#: Supports of the critical-speed analysis: every stabiliser, or only nodes in wall contact.
STABILISER_CONVENTIONS = ("supports", "contact")


@dataclass(frozen=True)
class Well(FieldUnits):
    """``[well]``: the hole (SI; inclination in degrees)."""

    TABLE = "well"

    hole_diameter: float = option("float", "m", "hole diameter", lo=0, lo_open=True, strings=True)
    mud_density: float = option("float", "kg/m^3", "mud density (0 = air)", lo=0.0, hi=3000.0, strings=True)
    inclination: float = _declared(INCLINATION)


@dataclass(frozen=True)
class HoleInclination(FieldUnits):
    r"""``[well]`` of a disc-chain or drill-string case: the inclination alone (degrees).

    Each disc then carries the constant lateral force :math:`W_i \sin\alpha` toward the low
    side (+x), :math:`W_i` its weight (``[discs] weight_n``, default :math:`(M_i + m_i) g`;
    for a string case the steel weight of its tributary length).
    """

    TABLE = "well"

    inclination: float = _declared(INCLINATION)


@dataclass(frozen=True)
class Operation(FieldUnits):
    """``[operation]``: exactly one of the weight on bit and the hook load (N)."""

    TABLE = "operation"

    weight_on_bit: float | None = option("float", "N", "weight on bit (compression at the bit)", default=None,
                                         lo=0.0, strings=True)
    hook_load: float | None = option("float", "N", "axial force at the top of the listed components "
                                     "(tension positive; the weight on bit follows from it)", default=None,
                                     strings=True)

    def _check(self, where: str) -> None:
        if (self.weight_on_bit is None) == (self.hook_load is None):
            given = "both" if self.weight_on_bit is not None else "neither"
            raise InputError(where or "operation", given,
                             "exactly one of weight_on_bit (e.g. '25 klbf') or hook_load (e.g. '60 klbf')")


@dataclass(frozen=True)
class ModelSettings(FieldUnits):
    """``[model]``: boundary conditions, mesh, added mass and the support convention."""

    TABLE = "model"

    bit: str = option("choice", doc="lateral condition at the bit", default="pinned", choices=BIT_CONDITIONS)
    top: str = option("choice", doc="lateral condition at the top of the listed components", default="pinned",
                      choices=TOP_CONDITIONS)
    max_element_length: float = option("float", "m", "longest finite element", default=1.0, lo=0.01, hi=10.0,
                                       strings=True)
    added_mass_coefficient: float = option("float", "1", "added mass of the displaced mud in lateral motion, "
                                           "C_a", default=1.0, lo=0.0, hi=10.0)
    stabilisers: str = option("choice", doc="supports of the critical-speed analysis: every stabiliser "
                              "(supports) or only the nodes in wall contact (contact)", default="supports",
                              choices=STABILISER_CONVENTIONS)
    tricone: bool = option("bool", doc="roller-cone (tricone) bit: adds the axial 3x excitation",
                           default=False)
    modes: int = option("int", "1", "lateral modes computed (at least; every mode whose 1x critical speed can "
                        "fall in the rpm range is added)", default=10, lo=1, hi=200)
