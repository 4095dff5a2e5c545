"""What ``drillwhirl bha CASE --json`` prints: the assembly, its weights and its joints (SI)."""
from __future__ import annotations

from .bha import Bha
from .loads import air_weight_per_length, buoyed_weight_per_length
from .mesh import joints

__all__ = ["bha_summary"]


def bha_summary(bha: Bha) -> dict:
    """The assembly's lengths, weights, operating point and every joint, from the bit up.

    Keys: ``length_m``, ``air_weight_n``, ``buoyed_weight_n``, ``buoyancy_factor``,
    ``weight_on_bit_n``, ``hook_load_n`` (axial force at the top of the listed components,
    tension positive), ``neutral_point_m`` (height above the bit of zero effective axial
    force, None where there is none), ``inclination_deg``, ``hole_diameter_m``,
    ``mud_density_kg_m3`` and ``components``: one entry per joint with ``kind``, ``name``,
    ``component`` (index in the case), ``bottom_m``, ``top_m``, ``od_m``, ``id_m``,
    ``blade_od_m`` (None if none), ``blades``, ``clearance_m`` = (hole - (blade_od or
    od))/2, ``linear_weight_n_per_m`` (buoyed) and ``air_linear_weight_n_per_m``.
    """
    rho = bha.well.mud_density
    comps = [{
        "kind": j.kind, "name": j.spec.label, "component": j.component,
        "bottom_m": j.bottom_m, "top_m": j.top_m, "od_m": j.spec.od, "id_m": j.spec.id,
        "blade_od_m": j.spec.blade_od, "blades": j.spec.blades, "clearance_m": j.clearance_m,
        "linear_weight_n_per_m": buoyed_weight_per_length(j.spec, rho),
        "air_linear_weight_n_per_m": air_weight_per_length(j.spec),
    } for j in joints(bha)]
    return {
        "name": bha.name,
        "length_m": bha.length,
        "air_weight_n": bha.air_weight,
        "buoyed_weight_n": bha.buoyed_weight,
        "buoyancy_factor": bha.buoyancy_factor,
        "weight_on_bit_n": bha.weight_on_bit,
        "hook_load_n": bha.hook_load,
        "neutral_point_m": bha.neutral_point,
        "inclination_deg": bha.well.inclination,
        "hole_diameter_m": bha.well.hole_diameter,
        "mud_density_kg_m3": rho,
        "components": comps,
    }
