"""``drillwhirl reduce``: the lumped N-stabiliser chain of a string case, next to the FE model.

Examples::

    drillwhirl reduce paper-drillstring --json
    drillwhirl reduce paper-drillstring --hook-load 3.5MN --stabilisers 10 --form nearest-neighbour --json
"""
from __future__ import annotations

import json
import math

import click
import numpy as np

from ..case import load_case
from ..case.case import EXCITE_MODE, HOOK_LOAD
from ..errors import InputError
from ..model.modes import lateral_modes, modal_participation, torsional_modes
from ..reduce.unbalance import tune_string_to_mode
from ..study import case_reduction
from ..study.bha import fe_lateral_hz
from ..study.bha_case import bha_case_chain
from ..reduce.settings import StabiliserSettings
from ..schema import get_option
from ..units import KLBF_N, parse_quantity
from .options import case_option

__all__ = ["reduce", "COMMANDS", "reduction_summary", "bha_reduction_summary"]


def bha_reduction_summary(case, excite_mode: int | None = None) -> dict:
    """``reduce --json`` of a BHA case: the stations, their masses, weights, walls, the
    lumped against the finite-element lateral frequencies (about the static state, wall
    off) and the chain's unbalance (SI, Hz)."""
    chain, attrs, red = bha_case_chain(case, excite_mode=excite_mode)
    out = {"case": case.name, "case_kind": "bha", **red.as_dict(),
           "fe_hz": _list(fe_lateral_hz(red, min(red.n, 6))),
           "eccentric_mass_kg": _list(chain.eccentric_mass), "eccentricity_m": _list(chain.eccentricity),
           "lateral_damping_n_s_per_m": _list(chain.lateral_damping),
           "torsional_damping_n_m_s_per_rad": _list(chain.torsional_damping),
           "torsional_hz": _list(torsional_modes(chain).frequency_hz), "modelling_choices": attrs["modelling_choices"]}
    return out


def _num(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def _list(a) -> list:
    arr = np.asarray(a, dtype=float)
    if arr.ndim == 0:
        return _num(arr)
    return [_list(v) for v in arr] if arr.ndim > 1 else [_num(v) for v in arr]


def reduction_summary(case_name: str, hook_load: str | None = None, stabilisers: int | None = None,
                      form: str | None = None, excite_mode: int | None = None) -> dict:
    """Everything ``reduce --json`` prints (SI units, frequencies in Hz)."""
    case = load_case(case_name)
    if case.kind == "bha":
        if hook_load is not None or stabilisers is not None or form is not None:
            raise InputError("--hook-load/--stabilisers/--form", hook_load or stabilisers or form,
                             "nothing for a BHA case (its stations follow from its statics)")
        return bha_reduction_summary(case, excite_mode)
    if case.kind != "string":
        raise InputError("CASE", case_name, "a drill-string case (with a [string] table) or a BHA case, e.g. paper-drillstring, bha-8.5in-vertical")
    h = None if hook_load is None else parse_quantity(hook_load, "force", "--hook-load")
    if stabilisers is not None and stabilisers < 1:
        raise InputError("--stabilisers", stabilisers, "an integer >= 1")
    red, chain, st = case_reduction(case, h, stabilisers, form)
    mode = excite_mode if excite_mode is not None else case.excite_mode
    if mode is not None:
        chain = tune_string_to_mode(chain, mode, st["eccentricity_m"])
    lat = lateral_modes(chain)
    tor = torsional_modes(chain)
    k = min(red.lumped_hz.size, red.fe_hz.size)
    return {
        "case": case.name,
        "hook_load_n": red.hook_load_n,
        "min_hook_load_n": red.min_hook_load_n,
        "hook_load_over_min": red.hook_load_n / red.min_hook_load_n,
        "form": red.form,
        "geometric_stiffness": red.geometric,
        "n_stabilisers": red.n,
        "positions_m": _list(red.depths_m),
        "positions_rule": red.depths_rule,
        "masses_kg": _list(red.lateral_mass_kg),
        "string_masses_kg": _list(red.string_mass_kg),
        "stabiliser_masses_kg": _list(red.stabiliser_mass_kg),
        "tributary_edges_m": _list(red.lateral_edges_m),
        "stiffness_n_per_m": _list(red.stiffness_n_per_m),
        "lumped_hz": _list(red.lumped_hz),
        "fe_hz": _list(red.fe_hz),
        "lumped_over_fe": _list(red.lumped_hz[:k] / red.fe_hz[:k]),
        "lateral_shapes": _list(lat.shapes.T),
        "polar_inertia_kg_m2": _list(red.polar_inertia_kg_m2),
        "torsional_stiffness_n_m_per_rad": _list(red.torsional_stiffness_n_m_per_rad),
        "torsional_segments_n_m_per_rad": _list(red.torsional_segments_n_m_per_rad),
        "torsional_hz": _list(tor.frequency_hz),
        "radius_m": _list(chain.radius),
        "clearance_m": _list(chain.clearance),
        "axial_force_n": _list(red.axial_force_n),
        "neutral_point_m": _num(red.neutral_point_m),
        "string_weight_n": red.string_weight_n,
        "weight_on_bit_n": red.string_weight_n - red.hook_load_n,
        "fe_elements": red.n_elements,
        "excite_mode": mode,
        "eccentric_mass_kg": _list(chain.eccentric_mass),
        "eccentricity_m": _list(chain.eccentricity),
        "phase_rad": _list(chain.phase),
        "modal_participation": _list(modal_participation(chain)),
        "lateral_damping_n_s_per_m": _list(chain.lateral_damping),
        "torsional_damping_n_m_s_per_rad": _list(chain.torsional_damping),
        "contact_stiffness_n_per_m": chain.contact.stiffness,
        "contact_damping_n_s_per_m": chain.contact.damping,
        "friction_coefficient": chain.contact.friction,
        "slip_velocity_m_per_s": chain.contact.slip_velocity,
        "contact_source": st["contact_source"],
    }


@click.command("reduce")
@click.argument("case_name", metavar="CASE")
@case_option("--hook-load", HOOK_LOAD, help="Hook load (N, kN, MN; e.g. 2.1MN). Default: the case's hook_load_n.")
@case_option("--stabilisers", get_option(StabiliserSettings, "count"), type=int,
             help="Number of stabilisers (equally spaced).")
@case_option("--form", get_option(StabiliserSettings, "form"), choice=True,
              help="Lateral stiffness: Guyan condensation (default) or the paper's Eq. 19 chain.")
@case_option("--excite-mode", EXCITE_MODE, type=int, help="Tune the unbalance to this lateral mode.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def reduce(case_name: str, hook_load, stabilisers, form, excite_mode, as_json: bool) -> None:
    """Reduce a string case to its stabiliser chain (a BHA case to its stations) and compare
    frequencies with the FE model."""
    out = reduction_summary(case_name, hook_load, stabilisers, form, excite_mode)
    if as_json:
        click.echo(json.dumps(out, indent=2))
        return
    if out.get("case_kind") == "bha":
        click.echo(f"{out['case']}: {len(out['z_m'])} stations at WOB {out['weight_on_bit_n'] / KLBF_N:.4g} "
                   f"klbf, {out['inclination_deg']:g} deg (top first)")
        for k, nm in enumerate(out["names"]):
            click.echo(f"  {k + 1:2d} {nm:40s} {out['kind'][k]:13s} mass {out['lateral_mass_kg'][k]:9.1f} kg  "
                       f"R/delta {out['radius_m'][k] / out['clearance_m'][k]:7.1f}  F_x {out['lateral_force_n'][k]:9.1f} N")
        click.echo("lateral Hz (lumped / FE): " + ", ".join(f"{a:.4g}/{b:.4g}" for a, b in zip(out["lumped_hz"],
                                                                                          out["fe_hz"])))
        return
    click.echo(f"{out['case']}: {out['n_stabilisers']} stabilisers ({out['form']}), hook load "
               f"{out['hook_load_n'] / 1e6:.4g} MN = {out['hook_load_over_min']:.4f} x minimum "
               f"{out['min_hook_load_n'] / 1e6:.4g} MN")
    click.echo("  depth (m)   mass (kg)   J (kg m^2)   axial force (N)   e (m)   phase (rad)")
    for i in range(out["n_stabilisers"]):
        click.echo(f"  {out['positions_m'][i]:9.3f} {out['masses_kg'][i]:11.1f} {out['polar_inertia_kg_m2'][i]:12.2f}"
                   f" {out['axial_force_n'][i]:17.0f} {out['eccentricity_m'][i]:7.4f} {out['phase_rad'][i]:9.4f}")
    click.echo("  mode   lumped (Hz)   FE (Hz)   lumped/FE   participation")
    for k, f in enumerate(out["lumped_hz"]):
        fe = out["fe_hz"][k] if k < len(out["fe_hz"]) else float("nan")
        click.echo(f"  {k + 1:4d} {f:13.5f} {fe:9.5f} {f / fe:11.4f} {out['modal_participation'][k]:15.3g}")
    click.echo("  torsional (Hz): " + " ".join(f"{f:.4g}" for f in out["torsional_hz"]))


COMMANDS = [reduce]
