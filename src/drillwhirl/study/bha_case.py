r"""BHA cases as disc chains: the case's BHA at a weight on bit and inclination, reduced
onto its stations (:mod:`drillwhirl.study.bha`), with the case's ``[whirl]`` unbalance and
damping and its ``[contact]`` wall (the BHA defaults of
:class:`~drillwhirl.contact.wall.ContactLaw` for keys it leaves out).

A map over weight on bit or inclination re-reduces the BHA per value on one station
layout: :func:`map_stations` takes the stations of every operating point of the map, so
every cell's chain has the same discs.
"""
from __future__ import annotations

import json
from typing import Sequence

import numpy as np

from ..case.case import Case
from ..errors import InputError
from ..model.chain import DiscChain
from ..model.modes import tune_to_mode
from ..statics.solve import solve_state, statics_model
from .bha import BhaReduction, bha_chain, bha_stations, fe_lateral_hz, reduce_bha

__all__ = ["bha_case_chain", "map_stations", "reduction_attrs"]


def _check(case: Case) -> None:
    if case.kind != "bha":
        raise InputError("CASE", case.name, "a BHA case (with [well], [operation], [model], [[components]])")


def map_stations(case: Case, weights_on_bit: Sequence[float | None], inclinations: Sequence[float | None]):
    """Station nodes shared by the operating points (WOB [N], inclination [deg]) pairs."""
    _check(case)
    states, model = [], None
    for w, a in zip(weights_on_bit, inclinations):
        b = case.bha.at(w, a, fields=("--weights-on-bit", "--param inclination"))
        model = model or statics_model(b)
        states.append(solve_state(model, b.weight_on_bit, b.well.inclination, states[-1] if states else None))
    return bha_stations(states, max_spacing_m=case.bha_whirl.max_station_spacing_m)


def reduction_attrs(red: BhaReduction, chain: DiscChain, case: Case) -> dict:
    """Dataset attrs recording the reduction and every modelling choice (str/number/1-D float)."""
    src = case.contact_source()
    c = chain.contact
    fe = fe_lateral_hz(red, min(red.n, 6))
    choices = [
        "stations: stabiliser middles + nodes on the wall in the statics (merged within 1 m) + body stations so "
        f"that no span exceeds {case.bha_whirl.max_station_spacing_m:g} m",
        "lateral stiffness: Guyan condensation of K_e + K_g(N) about the static state at the weight on bit",
        "lateral mass: steel + inner mud + C_a x displaced mud over the tributary length (half-spans at the "
        "pinned ends go to the supports); lateral force: buoyed weight of the tributary length x sin(inclination)",
        "torsion: GJ segments in series, the rotary holds the top, the bit is free",
        "R = blade OD/2 at stabilisers, body OD/2 elsewhere; clearance = (hole - contact diameter)/2",
        f"unbalance: {'1 mm x station lateral mass' if case.bha_whirl.unbalance_kg_m is None else 'given'}; "
        f"damping ratios {case.bha_whirl.lateral_damping_ratio:g} (lateral), "
        f"{case.bha_whirl.torsional_damping_ratio:g} (torsional)",
        f"contact: k_s = {c.stiffness:g} N/m ({src['stiffness_n_per_m']}), c_s = {c.damping:g} N s/m "
        f"({src['damping_n_s_per_m']}), mu_d = {c.friction:g}, V_0 = {c.slip_velocity:g} m/s "
        f"({src['slip_velocity_m_per_s']})",
    ]
    return {
        "case_kind": "bha",
        "weight_on_bit_n": red.weight_on_bit_n,
        "inclination_deg": red.inclination_deg,
        "hook_load_n": float(red.state.axial_force[-1]),
        "stabiliser_count": int(sum(k == "stabiliser" for k in red.kind)),
        "station_count": red.n,
        "station_height_m": red.z_m.astype(float),
        "station_kind": ", ".join(red.kind),
        "lumped_mass_kg": red.lateral_mass_kg.astype(float),
        "station_weight_n": red.weight_n.astype(float),
        "lumped_hz": np.asarray(red.lumped_hz, float),
        "fe_hz": np.asarray(fe, float),
        "wall_stiffness_source": src["stiffness_n_per_m"],
        "modelling_choices": "; ".join(choices),
        "reduction_json": json.dumps(red.as_dict(), sort_keys=True),
    }


def bha_case_chain(case: Case, weight_on_bit: float | None = None, inclination: float | None = None, *,
                   nodes: Sequence[int] | None = None, excite_mode: int | None = None,
                   with_attrs: bool = True) -> tuple[DiscChain, dict, BhaReduction]:
    """The disc chain of a BHA case at ``weight_on_bit`` [N] and ``inclination`` [deg]
    (default the case's), on ``nodes`` (default its own stations), tuned to
    ``excite_mode`` (default ``[excitation] excite_mode``); (chain, attrs, reduction)."""
    _check(case)
    red = reduce_bha(case.bha, weight_on_bit, inclination, nodes=nodes,
                     max_spacing_m=case.bha_whirl.max_station_spacing_m)
    chain = bha_chain(red, case.bha_whirl, case.contact)
    mode = excite_mode if excite_mode is not None else case.excite_mode
    if mode is not None:
        chain = tune_to_mode(chain, mode)
    attrs = reduction_attrs(red, chain, case) if with_attrs else {}
    if mode is not None:
        attrs["excite_mode"] = int(mode)
    return chain, attrs, red
