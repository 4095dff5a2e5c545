r"""The user's bottom-hole assembly and hole: a validated :class:`Bha` (the case kind "bha").

A BHA case file has the top-level keys ``name``, ``description`` and the tables

* ``[well]`` -- :class:`~drillwhirl.bha.settings.Well` (hole diameter, inclination, mud);
* ``[operation]`` -- :class:`~drillwhirl.bha.settings.Operation` (weight on bit or hook load);
* ``[model]`` -- :class:`~drillwhirl.bha.settings.ModelSettings`;
* ``[[components]]`` -- :class:`~drillwhirl.bha.components.Component`, from the bit upward.

Cross-checks (each an :class:`~drillwhirl.errors.InputError` naming the TOML path): the bit,
if listed, is the first component and the only one; no body or blade diameter exceeds the
hole; the mud is lighter than every component; the weight on bit lies in
:math:`0 \le \mathrm{WOB} \le W_b`, the buoyed weight of the listed components (with a hook
load :math:`H`: :math:`\mathrm{WOB} = W_b\cos\alpha - H`).  In an inclined hole a weight on
bit above :math:`W_b\cos\alpha` leaves the top in compression (the string above pushes);
that is allowed.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ..errors import InputError
from ..schema import Validated, check_keys
from ..units import KLBF_N
from .components import Component
from .fields import quantity
from .loads import air_weight_per_length, buoyed_weight_per_length, cos_deg, neutral_point
from .settings import ModelSettings, Operation, Well

__all__ = ["BHA_KEYS", "Bha", "bha_from_table", "bha_to_table"]

#: Top-level keys of a BHA case.
BHA_KEYS = ("name", "description", "well", "operation", "model", "components")



def _force(x: float) -> str:
    return f"{x:.6g} N ({x / KLBF_N:.4g} klbf)"


@dataclass(frozen=True)
class Bha(Validated):
    """A validated BHA in its hole at one operating point (SI; angles in degrees).

    Attributes
    ----------
    name, description : str
    well : Well
    operation : Operation
    model : ModelSettings
    components : tuple of Component
        From the bit upward.
    """

    name: str
    description: str
    well: Well
    operation: Operation
    model: ModelSettings
    components: tuple[Component, ...]

    def _api_where(self) -> str:
        return ""

    def _check(self, where: str) -> None:
        comps = self.components
        if not isinstance(comps, (list, tuple)) or not comps or not all(isinstance(c, Component) for c in comps):
            raise InputError("components", comps, "a non-empty array of tables [[components]], from the bit upward")
        object.__setattr__(self, "components", tuple(comps))
        hole = self.well.hole_diameter
        for i, c in enumerate(self.components):
            if c.kind == "bit" and i != 0:
                raise InputError(f"components[{i}].kind", c.kind, "'bit' only as the first component (they are "
                                                                  "listed from the bit upward) and only once")
            key = "od" if c.blade_od is None or c.od > hole else "blade_od"
            if c.contact_diameter > hole or c.od > hole:
                raise InputError(f"components[{i}].{key}", getattr(c, key),
                                 f"<= the hole diameter well.hole_diameter = {hole:g} m")
            if not self.well.mud_density < c.density:
                raise InputError("well.mud_density", self.well.mud_density,
                                 f"< the density of components[{i}] ({c.density:g} kg/m^3)")
        self.check_weight_on_bit(self.weight_on_bit, "operation.hook_load" if self.operation.weight_on_bit is None
                                 else "operation.weight_on_bit")

    # ------------------------------------------------------------------ weights
    @property
    def length(self) -> float:
        """Length of the listed components (m)."""
        return float(sum(c.total_length for c in self.components))

    @property
    def air_weight(self) -> float:
        """Weight in air of the listed components (N)."""
        return float(sum(air_weight_per_length(c) * c.total_length for c in self.components))

    @property
    def buoyed_weight(self) -> float:
        r"""Buoyed weight :math:`W_b` of the listed components (N)."""
        rho = self.well.mud_density
        return float(sum(buoyed_weight_per_length(c, rho) * c.total_length for c in self.components))

    @property
    def buoyancy_factor(self) -> float:
        r"""Buoyed over air weight; :math:`1 - \rho_m/\rho_s` for a BHA of one density."""
        return self.buoyed_weight / self.air_weight

    @property
    def weight_on_bit(self) -> float:
        r"""WOB (N): given, or :math:`W_b\cos\alpha - H` from the hook load."""
        if self.operation.weight_on_bit is not None:
            return self.operation.weight_on_bit
        return self.buoyed_weight * cos_deg(self.well.inclination) - self.operation.hook_load

    @property
    def hook_load(self) -> float:
        r"""Axial force at the top of the listed components, :math:`W_b\cos\alpha - \mathrm{WOB}` (N)."""
        return self.buoyed_weight * cos_deg(self.well.inclination) - self.weight_on_bit

    @property
    def neutral_point(self) -> float | None:
        """Height above the bit of zero effective axial force (m), or None."""
        return neutral_point(self.components, self.well.mud_density, self.well.inclination, self.weight_on_bit)

    # ------------------------------------------------------------------ overrides
    def check_weight_on_bit(self, wob: float, field: str) -> float:
        """``wob`` (N) if ``0 <= wob <= W_b``, else an InputError naming ``field``."""
        wb = self.buoyed_weight
        if not 0.0 <= wob <= wb * (1.0 + 1e-12):
            if field.endswith("hook_load"):
                cos_a = cos_deg(self.well.inclination)
                raise InputError(field, _force(self.operation.hook_load),
                                 f"between {_force(wb * (cos_a - 1.0))} and {_force(wb * cos_a)}, so that the weight "
                                 f"on bit W_b cos(inclination) - hook_load lies in 0 ... the buoyed weight of the "
                                 f"listed components {_force(wb)} (it is {_force(wob)})")
            raise InputError(field, _force(wob), f"a weight on bit between 0 and the buoyed weight of the listed "
                                         f"components, {_force(wb)}")
        return float(min(wob, wb))

    def at(self, weight_on_bit: Any = None, inclination: Any = None, *,
           fields: tuple[str, str] = ("weight_on_bit", "inclination")) -> "Bha":
        """The same BHA at another weight on bit (N, or a string with a unit) and/or
        inclination (degrees, or a string); errors name ``fields``."""
        b = self
        if inclination is not None:
            inc = quantity(inclination, "deg", fields[1])
            if not 0.0 <= inc <= 90.0:
                raise InputError(fields[1], inclination, "an inclination between 0 and 90 degrees")
            b = replace(b, well=replace(b.well, inclination=inc))
        if weight_on_bit is not None:
            wob = b.check_weight_on_bit(quantity(weight_on_bit, "N", fields[0]), fields[0])
            b = replace(b, operation=Operation(weight_on_bit=wob))
        elif inclination is not None and self.operation.weight_on_bit is None:
            b.check_weight_on_bit(b.weight_on_bit, fields[1])
        return b


def bha_from_table(table: dict, source: str = "") -> Bha:
    """A :class:`Bha` from a parsed BHA case (top-level keys :data:`BHA_KEYS`)."""
    check_keys(table, BHA_KEYS, "")
    name = table.get("name", "bha")
    if not isinstance(name, str):
        raise InputError("name", name, "a string")
    desc = table.get("description", "")
    if not isinstance(desc, str):
        raise InputError("description", desc, "a string")
    well = Well.from_table(table.get("well"), "well")
    op = Operation.from_table(table.get("operation"), "operation")
    model = ModelSettings.from_table(table.get("model"), "model")
    raw = table.get("components")
    if not isinstance(raw, list) or not raw:
        raise InputError("components", raw, "a non-empty array of tables [[components]], from the bit upward")
    comps = []
    for i, t in enumerate(raw):
        if not isinstance(t, dict):
            raise InputError(f"components[{i}]", t, "a table with keys " + ", ".join(Component.file_keys()))
        comps.append(Component.from_table(t, f"components[{i}]"))
    return Bha(name=name, description=desc, well=well, operation=op, model=model, components=tuple(comps))


def bha_to_table(bha: Bha) -> dict:
    """The BHA as a case table in SI numbers (inverse of :func:`bha_from_table`)."""
    return {"name": bha.name, "description": bha.description, "well": bha.well.to_table(),
            "operation": bha.operation.to_table(), "model": bha.model.to_table(),
            "components": [c.to_table() for c in bha.components]}
