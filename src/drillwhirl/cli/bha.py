"""``drillwhirl bha``, ``statics`` and ``critical-speeds``: the user's own BHA.

Examples::

    drillwhirl bha bha-8.5in-vertical --json
    drillwhirl statics bha-12.25in-tangent --weight-on-bit "30 klbf" --json
    drillwhirl critical-speeds bha-12.25in-tangent --rpm 40:220 --json
    drillwhirl critical-speeds bha-12.25in-tangent --weight-on-bit 5klbf:40klbf:36 --out crit.nc
    drillwhirl plot crit.nc --out figs/          # the drillers' chart

Options with a unit take a plain SI number or a string with a unit ("25 klbf", "110 kN",
"2.5deg"); ``--rpm`` takes plain numbers in rpm (or a speed with a unit, "2Hz").
"""
from __future__ import annotations

import json

import click
import numpy as np

from ..bha.bha import Bha
from ..bha.settings import ModelSettings, Operation, Well
from ..bha.fields import quantity
from ..bha.summary import bha_summary
from ..case import load_case
from ..critical.analysis import DEFAULT_RPM, check_rpm_range, critical_sweep
from ..critical.dataset import critical_dataset
from ..errors import InputError
from ..netcdf import write_dataset
from ..statics.solve import solve_statics
from ..schema import get_option
from ..units import INCH_M, KLBF_N
from .options import case_option, int_option, netcdf_out

__all__ = ["COMMANDS", "bha", "statics", "critical_speeds_cmd", "load_bha"]

_FIELDS = ("--weight-on-bit", "--inclination")


def load_bha(name: str) -> Bha:
    """The BHA of a case (InputError for another kind of case)."""
    c = load_case(name)
    if c.kind != "bha":
        raise InputError("CASE", name, "a BHA case (tables [well], [operation] and [[components]]), e.g. "
                                       "bha-8.5in-vertical or bha-12.25in-tangent")
    return c.bha


def _wob_values(text: str | None, bha: Bha) -> np.ndarray | None:
    """``--weight-on-bit``: one force, or START:STOP:COUNT (endpoints included)."""
    if text is None:
        return None
    parts = str(text).split(":")
    field = "--weight-on-bit"
    if len(parts) == 1:
        return np.array([bha.check_weight_on_bit(quantity(parts[0], "N", field), field)])
    if len(parts) != 3:
        raise InputError(field, text, "a force (e.g. 25klbf) or START:STOP:COUNT (e.g. 5klbf:40klbf:36)")
    a, b = quantity(parts[0], "N", field + " (start)"), quantity(parts[1], "N", field + " (stop)")
    n = int_option(parts[2], field + " (count)", 1)
    if n > 1 and not b > a:
        raise InputError(field, text, "STOP greater than START")
    vals = np.array([a]) if n == 1 else np.linspace(a, b, n)
    for v in (vals[0], vals[-1]):
        bha.check_weight_on_bit(float(v), field)
    return vals


def _rpm_value(text: str, field: str) -> float:
    try:
        return float(text)
    except ValueError:
        return 60.0 * quantity(text, "Hz", field)


def _rpm_range(text: str | None) -> tuple[float, float]:
    if text is None:
        return DEFAULT_RPM
    parts = str(text).split(":")
    if len(parts) != 2:
        raise InputError("--rpm", text, "LO:HI in rpm, e.g. 40:220")
    return _rpm_value(parts[0], "--rpm"), _rpm_value(parts[1], "--rpm")


@click.command("bha")
@click.argument("case_name", metavar="CASE")
@click.option("--json", "as_json", is_flag=True, help="Print JSON (SI units).")
def bha(case_name: str, as_json: bool) -> None:
    """The assembly: lengths, weights, buoyancy, weight on bit, hook load, neutral point
    and every joint with its clearance."""
    out = bha_summary(load_bha(case_name))
    if as_json:
        click.echo(json.dumps(out, indent=2))
        return
    click.echo(f"{out['name']}: {out['length_m']:.2f} m, hole {out['hole_diameter_m'] / INCH_M:.3f} in, "
               f"inclination {out['inclination_deg']:g} deg, mud {out['mud_density_kg_m3']:.1f} kg/m^3")
    click.echo(f"  air weight {out['air_weight_n'] / 1e3:.2f} kN, buoyed {out['buoyed_weight_n'] / 1e3:.2f} kN "
               f"(buoyancy factor {out['buoyancy_factor']:.4f})")
    npt = out["neutral_point_m"]
    click.echo(f"  WOB {out['weight_on_bit_n'] / 1e3:.2f} kN ({out['weight_on_bit_n'] / KLBF_N:.2f} klbf), hook load "
               f"at the top {out['hook_load_n'] / 1e3:.2f} kN, neutral point "
               + ("none" if npt is None else f"{npt:.2f} m above the bit"))
    click.echo("   kind        bottom m    top m   od in   id in  clearance in  buoyed N/m  name")
    for c in out["components"]:
        click.echo(f"   {c['kind']:10s} {c['bottom_m']:8.2f} {c['top_m']:8.2f} {c['od_m'] / INCH_M:7.3f} "
                   f"{c['id_m'] / INCH_M:7.3f} {c['clearance_m'] / INCH_M:13.4f} {c['linear_weight_n_per_m']:11.1f}"
                   f"  {c['name']}")


@click.command("statics")
@click.argument("case_name", metavar="CASE")
@case_option("--weight-on-bit", get_option(Operation, "weight_on_bit"),
             help="Weight on bit (N or e.g. '25 klbf'); default: the case's.")
@case_option("--inclination", get_option(Well, "inclination"),
             help="Hole inclination (degrees, or e.g. '0.5 rad'); default: the case's.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON (SI units).")
def statics(case_name: str, weight_on_bit, inclination, as_json: bool) -> None:
    """Static deflection of the BHA in its hole with one-sided wall contact: contacts and
    side forces, bit side force, deflection (positive toward the low side)."""
    b = load_bha(case_name).at(weight_on_bit, inclination, fields=_FIELDS)
    st = solve_statics(b)
    out = st.to_dict()
    if as_json:
        click.echo(json.dumps(out, indent=2))
        return
    click.echo(f"{b.name}: WOB {st.weight_on_bit / KLBF_N:.2f} klbf, inclination {st.inclination:g} deg, "
               f"{len(out['contacts'])} wall contacts")
    click.echo(f"  bit side force {out['bit_side_force_n']:.1f} N (+ toward the low side), bit tilt "
               f"{out['bit_tilt_deg']:.4f} deg, max deflection {out['max_deflection_m'] * 1e3:.2f} mm")
    click.echo("   position m   side   force N   kind")
    for c in out["contacts"]:
        click.echo(f"   {c['position_m']:10.2f}   {c['side']:4s} {c['side_force_n']:9.1f}   {c['kind']} ({c['name']})")


@click.command("critical-speeds")
@click.argument("case_name", metavar="CASE")
@case_option("--weight-on-bit", get_option(Operation, "weight_on_bit"),
              help="Weight on bit, or START:STOP:COUNT for a sweep (N or with a unit, e.g. 5klbf:40klbf:36).")
@case_option("--inclination", get_option(Well, "inclination"), help="Hole inclination (degrees or with a unit).")
@click.option("--rpm", default=None,
              help=f"Rotary-speed range LO:HI in rpm (default {DEFAULT_RPM[0]:g}:{DEFAULT_RPM[1]:g}).")
@click.option("--margin", default=0.1, show_default=True, type=float,
              help="Relative distance of a safe speed from every critical speed.")
@click.option("--tricone/--no-tricone", default=None, help="Roller-cone bit: add the axial 3x excitation "
                                                           "(default: [model] tricone).")
@case_option("--stabilisers", get_option(ModelSettings, "stabilisers"), choice=True,
              help="Supports of the modal analysis (default: [model] stabilisers).")
@case_option("--modes", get_option(ModelSettings, "modes"),
             help="Modes computed at least per motion (default: [model] modes).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON (SI units, rpm).")
@click.option("--out", default=None, help="Write the sweep Dataset (netCDF, .nc); plot it with drillwhirl plot.")
def critical_speeds_cmd(case_name, weight_on_bit, inclination, rpm, margin, tricone, stabilisers, modes, as_json,
                        out) -> None:
    """Critical rotary speeds of the BHA about its static state (lateral 1x and blade pass,
    axial 3x for tricone bits, torsional 1x) and the safe rpm windows."""
    outp = None if out is None else netcdf_out(out, "CRITICAL.nc")
    rng, m = check_rpm_range(_rpm_range(rpm), margin, "--rpm", "--margin")
    n_modes = int_option(modes, "--modes", 1)
    b = load_bha(case_name).at(None, inclination, fields=_FIELDS)
    wobs = _wob_values(weight_on_bit, b)
    if wobs is None:
        wobs = np.array([b.weight_on_bit])
    results = critical_sweep(b, wobs, rpm=rng, margin=m, tricone=tricone, convention=stabilisers, modes=n_modes,
                             field="--weight-on-bit")
    if outp is not None:
        write_dataset(critical_dataset(results, case=case_name), outp)
    if as_json:
        if len(results) == 1:
            click.echo(json.dumps(results[0].to_dict(), indent=2))
        else:
            click.echo(json.dumps({"weight_on_bit_n": wobs.tolist(), "analyses": [r.to_dict() for r in results]},
                                  indent=2))
        return
    if len(results) > 1:
        click.echo(f"{b.name}: {len(results)} weights on bit, stabilisers = {results[0].convention}, rpm "
                   f"{rng[0]:g}-{rng[1]:g}, margin {m:g}")
        click.echo("   WOB klbf   f1 Hz    f2 Hz    f3 Hz  contacts  safe rpm")
        for r in results:
            f = r.lateral.frequency_hz
            click.echo(f"   {r.state.weight_on_bit / KLBF_N:8.2f} " + " ".join(f"{x:8.3f}" for x in f[:3])
                       + f" {r.state.wall_contact_nodes.size:9d}  "
                       + (", ".join(f"{a:.0f}-{z:.0f}" for a, z in r.safe_rpm) or "none")
                       + ("  BUCKLED" if r.buckled else ""))
    else:
        d = results[0].to_dict()
        click.echo(f"{b.name}: WOB {d['weight_on_bit_n'] / KLBF_N:.2f} klbf, stabilisers = {d['stabilisers']}"
                   + (" -- BUCKLED with these supports (negative lateral frequency)" if d["buckled"] else ""))
        click.echo("  lateral Hz:   " + " ".join(f"{f:.3f}" for f in d["lateral_hz"][:10])
                   + (" ..." if len(d["lateral_hz"]) > 10 else ""))
        click.echo("  axial Hz:     " + " ".join(f"{f:.3f}" for f in d["axial_hz"][:5]))
        click.echo("  torsional Hz: " + " ".join(f"{f:.3f}" for f in d["torsional_hz"][:5]))
        click.echo("  critical rpm: " + ", ".join(f"{c['rpm']:.0f} ({c['kind'][0]}{c['order']}x m{c['mode']})"
                                                 for c in d["critical_rpm"]))
        click.echo("  safe rpm:     " + (", ".join(f"{a:.0f}-{z:.0f}" for a, z in d["safe_rpm"]) or "none"))
    if outp is not None:
        click.echo(f"wrote {outp}")


COMMANDS = [bha, statics, critical_speeds_cmd]
