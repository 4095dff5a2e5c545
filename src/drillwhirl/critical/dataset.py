"""A critical-speed sweep over weight on bit as an xarray Dataset (``drillwhirl_kind = "critical"``).

Dimensions: ``weight_on_bit`` (N), ``mode`` (1, 2, ...; frequencies padded with NaN where a
weight on bit has fewer modes), ``excitation`` (one per excitation order), ``node`` (mesh
nodes, coordinate ``position_m`` above the bit) and ``rpm`` (a grid of the rotary-speed
range for the safe map).

============================  ================================  ==============================
variable                      dims                              meaning
============================  ================================  ==============================
``lateral_hz``                weight_on_bit, mode               lateral frequency (negative:
                                                                buckled with these supports)
``axial_hz``                  mode                              axial frequency
``torsional_hz``              mode                              torsional frequency
``critical_rpm``              weight_on_bit, excitation, mode   60 f / order (NaN: none)
``safe``                      weight_on_bit, rpm                1 outside every band to avoid
``hook_load_n``               weight_on_bit                     axial force at the top
``neutral_point_m``           weight_on_bit                     height of zero axial force
``bit_side_force_n``          weight_on_bit                     + toward the low side
``max_deflection_m``          weight_on_bit                     largest lateral deflection
``n_contacts``                weight_on_bit                     wall contacts above the bit
``buckled``                   weight_on_bit                     1 if a lateral omega^2 <= 0
``lateral_deflection_m``      weight_on_bit, node               + toward the low side
``contact_force_n``           weight_on_bit, node               force on the wall, + low side
``support``                   weight_on_bit, node               1 at the lateral supports
``axial_force_n``             weight_on_bit, node               effective axial force
``clearance_m``               node                              radial wall gap
============================  ================================  ==============================

Coordinates of ``excitation``: ``excitation_kind`` (lateral, axial, torsional),
``excitation_order`` and ``excitation_source``.  Attributes: ``drillwhirl_kind``, the case,
``rpm_min``/``rpm_max``, ``margin``, ``stabilisers``, ``inclination_deg``, the hole and
mud, and ``bha_json`` (the validated BHA in SI).
"""
from __future__ import annotations

import json
from typing import Sequence

import numpy as np
import xarray as xr

from ..bha.bha import bha_to_table
from .analysis import CriticalSpeeds
from .speeds import safe_mask

__all__ = ["critical_dataset"]


def _pad(rows: Sequence[np.ndarray], n: int) -> np.ndarray:
    out = np.full((len(rows), n), np.nan)
    for i, r in enumerate(rows):
        out[i, :r.size] = r
    return out


def critical_dataset(results: Sequence[CriticalSpeeds], case: str = "", rpm_points: int = 461) -> xr.Dataset:
    """The Dataset of a sweep (:func:`~drillwhirl.critical.analysis.critical_sweep`)."""
    first = results[0]
    beam = first.state.beam
    lat = [r.lateral.frequency_hz for r in results]
    n_mode = max([x.size for x in lat] + [first.axial.frequency_hz.size, first.torsional.frequency_hz.size])
    wob = np.array([r.state.weight_on_bit for r in results])
    lat_hz = _pad(lat, n_mode)
    exc = first.excitations
    crit = np.full((wob.size, len(exc), n_mode), np.nan)
    freq = {"axial": _pad([first.axial.frequency_hz], n_mode)[0], "torsional": _pad([first.torsional.frequency_hz],
                                                                                     n_mode)[0]}
    for i in range(wob.size):
        freq["lateral"] = lat_hz[i]
        for j, e in enumerate(exc):
            f = freq[e.motion]
            crit[i, j] = np.where(f > 0, 60.0 * f / e.order, np.nan)
    lo, hi = first.rpm_range
    rpm = np.linspace(lo, hi, rpm_points)
    safe = np.array([safe_mask(r.all_critical_rpm, rpm, r.margin) for r in results], dtype=np.int8)
    support = np.zeros((wob.size, beam.n_nodes), dtype=np.int8)
    for i, r in enumerate(results):
        support[i, r.lateral.supports] = 1
        support[i, 0] = 1
        if r.bha.model.top != "free":
            support[i, -1] = 1
    wd = ("weight_on_bit",)
    npt = [r.bha.at(r.state.weight_on_bit).neutral_point for r in results]

    def var(dims, data, units, long_name):
        return (dims, data, {"units": units, "long_name": long_name})

    ds = xr.Dataset(
        {
            "lateral_hz": var(("weight_on_bit", "mode"), lat_hz, "Hz", "lateral natural frequency about the static "
                              "state (negative: buckled)"),
            "axial_hz": var(("mode",), freq["axial"], "Hz", "axial natural frequency (bit on rock, top free)"),
            "torsional_hz": var(("mode",), freq["torsional"], "Hz", "torsional natural frequency (bit free, top "
                                "held by the rotary)"),
            "critical_rpm": var(("weight_on_bit", "excitation", "mode"), crit, "rpm",
                                "critical rotary speed 60 f / order"),
            "safe": var(("weight_on_bit", "rpm"), safe, "1", "1 where the rotary speed is at least margin away "
                        "from every critical speed"),
            "hook_load_n": var(wd, np.array([r.state.axial_force[-1] for r in results]), "N",
                               "effective axial force at the top of the listed components (tension positive)"),
            "neutral_point_m": var(wd, np.array([np.nan if x is None else x for x in npt]), "m",
                                   "height above the bit of zero effective axial force (NaN: none)"),
            "bit_side_force_n": var(wd, np.array([r.state.bit_side_force for r in results]), "N",
                                    "bit side force on the formation, positive toward the low side"),
            "max_deflection_m": var(wd, np.array([r.state.max_deflection for r in results]), "m",
                                    "largest lateral deflection"),
            "n_contacts": var(wd, np.array([r.state.wall_contact_nodes.size for r in results], dtype=np.int64), "1",
                              "wall contacts above the bit (nodes)"),
            "buckled": var(wd, np.array([r.buckled for r in results], dtype=np.int8), "1",
                           "1 if a lateral mode has omega^2 <= 0 with these supports"),
            "lateral_deflection_m": var(("weight_on_bit", "node"), np.array([r.state.deflection for r in results]),
                                        "m", "static lateral deflection, positive toward the low side"),
            "contact_force_n": var(("weight_on_bit", "node"), np.array([r.state.node_force for r in results]), "N",
                                   "force of the BHA on the wall or support, positive toward the low side"),
            "support": var(("weight_on_bit", "node"), support, "1", "1 at the lateral supports of the modal analysis"),
            "axial_force_n": var(("weight_on_bit", "node"), np.array([r.state.axial_force for r in results]), "N",
                                 "effective axial force, tension positive"),
            "clearance_m": var(("node",), beam.node_gap, "m", "radial wall gap of the node"),
        },
        coords={
            "weight_on_bit": ("weight_on_bit", wob, {"units": "N", "long_name": "weight on bit"}),
            "mode": ("mode", np.arange(1, n_mode + 1), {"units": "1", "long_name": "mode number"}),
            "excitation": ("excitation", np.arange(len(exc)), {"units": "1", "long_name": "excitation"}),
            "excitation_kind": ("excitation", [e.motion for e in exc], {"units": "1", "long_name": "motion excited"}),
            "excitation_order": ("excitation", np.array([e.order for e in exc], dtype=np.int64),
                                 {"units": "1", "long_name": "multiple of the rotary speed"}),
            "excitation_source": ("excitation", [e.source for e in exc], {"units": "1", "long_name": "source"}),
            "position_m": ("node", beam.z_nodes, {"units": "m", "long_name": "height above the bit"}),
            "rpm": ("rpm", rpm, {"units": "rpm", "long_name": "rotary speed"}),
        },
        attrs={
            "drillwhirl_kind": "critical",
            "case": case or first.bha.name,
            "description": first.bha.description,
            "rpm_min": float(lo), "rpm_max": float(hi), "margin": float(first.margin),
            "stabilisers": first.convention,
            "inclination_deg": float(first.state.inclination),
            "hole_diameter_m": float(first.bha.well.hole_diameter),
            "mud_density_kg_m3": float(first.bha.well.mud_density),
            "buoyed_weight_n": float(first.bha.buoyed_weight),
            "length_m": float(first.bha.length),
            "bit": first.bha.model.bit, "top": first.bha.model.top,
            "added_mass_coefficient": float(first.bha.model.added_mass_coefficient),
            "bha_json": json.dumps(bha_to_table(first.bha)),
        },
    )
    return ds
