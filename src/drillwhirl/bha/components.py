r"""One component of a bottom-hole assembly (``[[components]]``, listed from the bit upward).

Section properties (SI), from the outer and inner diameters :math:`d_o, d_i` of the body:

.. math::

    A = \tfrac{\pi}{4}(d_o^2 - d_i^2),\quad I = \tfrac{\pi}{64}(d_o^4 - d_i^4),\quad
    J = 2I,\quad EI,\ EA,\ GJ .

The steel mass per length is :math:`\mu_s = \rho_s A`, or the given ``linear_weight``
(tool joints, upsets and hard-banding included, as in the handbooks' "adjusted weight").
With a ``linear_weight`` the steel volume per length -- what the mud buoys -- is
:math:`\mu_s/\rho_s`, and the stiffnesses still come from the body diameters.  The polar
mass moment per length (torsion) is :math:`\mu_s (d_o^2 + d_i^2)/8`.

The diameter that touches the wall is ``blade_od`` for the bit (its gauge) and the
stabilisers (their blades), ``od`` elsewhere (and for a bit or stabiliser given without
``blade_od``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from ..schema import option
from .fields import FieldUnits

__all__ = ["KINDS", "BLADED", "STEEL_DENSITY", "STEEL_YOUNGS_MODULUS", "STEEL_SHEAR_MODULUS", "Component"]

#: Component kinds.  Only ``bit`` and ``stabiliser`` are treated specially (lateral
#: condition and wall gauge at the bit; supports and blades at the stabilisers); the others
#: are tubulars that differ by their data.
KINDS = ("bit", "stabiliser", "collar", "mwd", "motor", "jar", "sub", "hwdp", "pipe")
#: Kinds with blades (``blade_od``, ``blades``).
BLADED = ("bit", "stabiliser")
#: Steel defaults: 7850 kg/m³, 207 GPa (30e6 psi), 79.3 GPa (11.5e6 psi).
STEEL_DENSITY = 7850.0
STEEL_YOUNGS_MODULUS = 207e9
STEEL_SHEAR_MODULUS = 79.3e9


@dataclass(frozen=True)
class Component(FieldUnits):
    """A component of the BHA: ``count`` identical joints (SI after validation).

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    length : float
        Length of one joint (m).
    od, id : float
        Outer and inner (bore) diameter of the body (m), ``0 <= id < od``.
    count : int
        Number of identical joints (a stand of collars, joints of HWDP).
    blade_od : float or None
        Bit gauge or stabiliser blade diameter (m), ``>= od``; bit and stabiliser only.
    blades : int or None
        Number of blades (bit and stabiliser only): the blade-pass excitation order.
    linear_weight : float or None
        Steel mass per length (kg/m); a weight per length is accepted (divided by g_n).
    density, youngs_modulus, shear_modulus : float
        Material (kg/m³, Pa, Pa).
    name : str or None
        A label for outputs (default: the kind).
    """

    kind: str = option("choice", doc="component kind", choices=KINDS)
    length: float = option("float", "m", "length of one joint", lo=0, lo_open=True, strings=True)
    od: float = option("float", "m", "outer diameter of the body", lo=0, lo_open=True, strings=True)
    id: float = option("float", "m", "inner (bore) diameter", lo=0, strings=True)
    count: int = option("int", "1", "number of identical joints", default=1, lo=1)
    blade_od: float | None = option("float", "m", "bit gauge or stabiliser blade diameter (the diameter "
                                    "touching the wall)", default=None, lo=0, lo_open=True, strings=True)
    blades: int | None = option("int", "1", "number of blades (blade-pass order)", default=None, lo=1)
    linear_weight: float | None = option("float", "kg/m", "steel mass per length, e.g. '91 lbm/ft' (or a "
                                         "weight per length, '91 lbf/ft'); default density x area",
                                         default=None, lo=0, lo_open=True, strings=True)
    density: float = option("float", "kg/m^3", "material density", default=STEEL_DENSITY, lo=1000.0,
                            hi=25000.0, strings=True)
    youngs_modulus: float = option("float", "Pa", "Young's modulus E", default=STEEL_YOUNGS_MODULUS, lo=0,
                                   lo_open=True, strings=True)
    shear_modulus: float = option("float", "Pa", "shear modulus G", default=STEEL_SHEAR_MODULUS, lo=0,
                                  lo_open=True, strings=True)
    name: str | None = option("str", doc="label (default: the kind)", default=None)

    TABLE = "components"

    def _api_where(self) -> str:
        return f"Component({self.kind!r})"

    def _check(self, where: str) -> None:
        if not self.id < self.od:
            raise InputError(f"{where}.id", self.id, f"0 <= id < od = {self.od:g} m")
        for key in ("blade_od", "blades"):
            if getattr(self, key) is not None and self.kind not in BLADED:
                raise InputError(f"{where}.{key}", getattr(self, key),
                                 f"only for kind = 'bit' or 'stabiliser' (this one is {self.kind!r})")
        if self.blade_od is not None and self.blade_od < self.od:
            raise InputError(f"{where}.blade_od", self.blade_od, f">= od = {self.od:g} m (the blades stand out "
                                                                f"from the body)")
        if self.linear_weight is not None:
            solid = self.density * math.pi / 4.0 * self.od**2
            if self.linear_weight > solid:
                raise InputError(f"{where}.linear_weight", self.linear_weight,
                                 f"<= {solid:.6g} kg/m, the mass of a solid bar of od = {self.od:g} m at density "
                                 f"{self.density:g} kg/m^3 (the steel cannot displace more than the body)")
        if self.name is not None and not self.name.strip():
            raise InputError(f"{where}.name", self.name, "a non-empty string")

    # ------------------------------------------------------------------ derived (SI)
    @property
    def label(self) -> str:
        return self.name or self.kind

    @property
    def contact_diameter(self) -> float:
        """Diameter that touches the wall (m): ``blade_od``, else ``od``."""
        return self.od if self.blade_od is None else self.blade_od

    @property
    def body_area(self) -> float:
        r""":math:`\pi (d_o^2 - d_i^2)/4` (m²)."""
        return math.pi / 4.0 * (self.od**2 - self.id**2)

    @property
    def outer_area(self) -> float:
        r""":math:`\pi d_o^2/4` (m²): the displaced cylinder of the added mass."""
        return math.pi / 4.0 * self.od**2

    @property
    def bore_area(self) -> float:
        r""":math:`\pi d_i^2/4` (m²): the mud inside."""
        return math.pi / 4.0 * self.id**2

    @property
    def steel_mass_per_length(self) -> float:
        r""":math:`\mu_s` (kg/m): ``linear_weight`` or :math:`\rho_s A`."""
        return self.density * self.body_area if self.linear_weight is None else self.linear_weight

    @property
    def steel_volume_per_length(self) -> float:
        r""":math:`\mu_s / \rho_s` (m²): the volume the mud buoys."""
        return self.steel_mass_per_length / self.density

    @property
    def second_moment(self) -> float:
        r""":math:`I = \pi (d_o^4 - d_i^4)/64` (m⁴)."""
        return math.pi / 64.0 * (self.od**4 - self.id**4)

    @property
    def bending_stiffness(self) -> float:
        """:math:`EI` (N m²)."""
        return self.youngs_modulus * self.second_moment

    @property
    def axial_stiffness(self) -> float:
        """:math:`EA` (N)."""
        return self.youngs_modulus * self.body_area

    @property
    def torsional_stiffness(self) -> float:
        """:math:`GJ = G\\,2I` (N m²)."""
        return self.shear_modulus * 2.0 * self.second_moment

    @property
    def polar_inertia_per_length(self) -> float:
        r""":math:`\mu_s (d_o^2 + d_i^2)/8` (kg m): polar mass moment per length."""
        return self.steel_mass_per_length * (self.od**2 + self.id**2) / 8.0

    @property
    def total_length(self) -> float:
        """``count × length`` (m)."""
        return self.count * self.length
