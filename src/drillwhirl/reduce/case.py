r"""String cases: the ``[stabilisers]`` and ``[whirl]`` tables and :func:`reduced_chain`.

A string case (``[string]``, see :mod:`drillwhirl.beam.string`) becomes a disc chain by
reduction onto its stabilisers at the hook load.  The tables (every key SI, unit in the
name; per-stabiliser keys take one number for all or a list, top first)::

    hook_load_n = 2.1e6                 # top level; --hook-load overrides

    [stabilisers]
    count = 5                           # default 5; equally spaced z_i = i L/(N+1)
    # depths_m = [50.0, 100.0, 150.0, 200.0, 250.0]   # instead of count
    form = "condensed"                  # | "nearest-neighbour" (paper Eq. 19)
    geometric = "exact"                 # | "averaged" (FE geometric stiffness)
    mass_kg = 0.0                       # added stabiliser mass
    polar_inertia_kg_m2 = 0.0           # added stabiliser polar inertia
    # radius_m = 0.1143                 # default: outer radius of the string there
    clearance_m = 0.01                  # Table 3: delta
    eccentric_mass_kg = 1000.0          # not in the paper (see docs/reduce.md)
    eccentricity_m = 0.05               # Table 3: e
    phase_rad = 0.0
    # names = ["...", ...]

    [whirl]
    lateral_damping_n_s_per_m = 0.1         # Table 3: c
    torsional_damping_n_m_s_per_rad = 0.08  # Table 3: c_t

**Contact defaults for strings.**  ``[contact]`` keys that a string case does not give
take string defaults instead of the two-disc ones (1e5 N/m is meaningless for lumped
masses of 15--65 t): :data:`STRING_CONTACT_DEFAULTS`.

``[excitation] excite_mode`` tunes the unbalance pattern to that lateral mode
(:func:`drillwhirl.model.modes.tune_to_mode`) after the reduction.
"""
from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np

from ..case.case import CONTACT_FIELDS, Case
from ..case.schema import Field, check_keys, value
from ..errors import InputError
from ..model.chain import ContactLaw, DiscChain
from ..model.modes import lateral_modes, torsional_modes, tune_to_mode
from .condense import FORMS
from .reduction import StringReduction, chain_from_reduction, reduce_string
from .stations import DEFAULT_COUNT

__all__ = ["STABILISER_FIELDS", "WHIRL_FIELDS", "STRING_CONTACT_DEFAULTS", "DEFAULT_ECCENTRIC_MASS_KG",
           "stabiliser_settings", "whirl_settings", "string_contact", "case_reduction", "reduced_chain",
           "reduction_attrs", "rolling_penetration"]

#: Eccentric mass per stabiliser (kg) when the case gives none (see docs/reduce.md).
DEFAULT_ECCENTRIC_MASS_KG = 1000.0

STABILISER_FIELDS = (
    Field("count", "int", "1", "number of stabilisers (equally spaced, z_i = i L/(N+1))", lo=1, default=None),
    Field("depths_m", "floats", "m", "stabiliser depths below the top, strictly increasing", lo=0, lo_open=True,
          default=None),
    Field("form", "str", choices=FORMS, default="condensed",
          doc="lateral stiffness: static condensation or the paper's nearest-neighbour Eq. 19"),
    Field("geometric", "str", choices=("exact", "averaged"), default="exact",
          doc="FE geometric stiffness formulation"),
    Field("mass_kg", "floats", "kg", "added stabiliser mass", lo=0, default=0.0),
    Field("polar_inertia_kg_m2", "floats", "kg m^2", "added stabiliser polar inertia", lo=0, default=0.0),
    Field("radius_m", "floats", "m", "contact radius R (default: string outer radius)", lo=0, lo_open=True,
          default=None),
    Field("clearance_m", "floats", "m", "radial clearance to the borehole wall", lo=0, lo_open=True, default=0.01),
    Field("eccentric_mass_kg", "floats", "kg", "eccentric mass m (part of the lumped mass)", lo=0,
          default=DEFAULT_ECCENTRIC_MASS_KG),
    Field("eccentricity_m", "floats", "m", "radius e of the eccentric mass", lo=0, default=0.05),
    Field("phase_rad", "floats", "rad", "angular position of the eccentric mass", default=0.0),
    Field("names", "names"),
)
WHIRL_FIELDS = (
    Field("lateral_damping_n_s_per_m", "floats", "N s/m", "lateral damping c per stabiliser", lo=0, default=0.1),
    Field("torsional_damping_n_m_s_per_rad", "floats", "N m s/rad", "torsional damping c_t per stabiliser", lo=0,
          default=0.08),
)

#: ``[contact]`` values of a string case for keys the case leaves out.
STRING_CONTACT_DEFAULTS = {
    "stiffness_n_per_m": 1e8,       # k_s: penetration < 1 % of delta in rolling whirl (docs/reduce.md)
    "damping_n_s_per_m": 1e5,       # c_s: restitution ~ 0.9 for the 15-65 t lumped masses
    "slip_velocity_m_per_s": 1e-3,  # V_0: small against R Omega = 3.6-29 mm/s
}
_CONTACT_ATTR = {"stiffness_n_per_m": "stiffness", "damping_n_s_per_m": "damping",
                 "slip_velocity_m_per_s": "slip_velocity"}


def _count(v, field: str) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise InputError(field, v, "an integer >= 1 (number of stabilisers)")
    return int(v)


def stabiliser_settings(case: Case, stabilisers: int | None = None) -> dict:
    """Validated ``[stabilisers]`` table (``stabilisers`` overrides the count, e.g. ``--stabilisers``).

    Returns a dict with ``depths_m`` (list or None), ``count``, ``form``, ``geometric`` and the
    per-stabiliser values (arrays of length ``count``; ``radius_m`` may be None).
    """
    t = {} if case.stabilisers is None else case.stabilisers
    check_keys(t, STABILISER_FIELDS, "stabilisers")
    count = value(t, STABILISER_FIELDS[0], "stabilisers")
    depths = value(t, STABILISER_FIELDS[1], "stabilisers")
    if depths is not None and count is not None and count != depths.size:
        raise InputError("stabilisers.count", count, f"{depths.size}, the number of stabilisers.depths_m "
                         f"(or leave count out)")
    n = depths.size if depths is not None else (count if count is not None else DEFAULT_COUNT)
    if stabilisers is not None:
        k = _count(stabilisers, "--stabilisers")
        if depths is not None and k != depths.size:
            raise InputError("--stabilisers", stabilisers,
                             f"{depths.size} (the case gives stabilisers.depths_m); remove depths_m from the case "
                             f"to place {k} stabilisers equally spaced")
        n = k
    out = {"count": int(n), "depths_m": None if depths is None else depths.tolist()}
    for f in STABILISER_FIELDS[2:]:
        if f.name == "names":
            v = t.get("names")
            if v is not None and (not isinstance(v, list) or len(v) != n or not all(isinstance(s, str) for s in v)):
                raise InputError("stabilisers.names", v, f"a list of {n} strings")
            out["names"] = None if v is None else tuple(v)
        elif f.kind == "floats":
            out[f.name] = value(t, f, "stabilisers", n) if f.name in t or f.default is None else \
                np.full(n, float(f.default))
        else:
            out[f.name] = value(t, f, "stabilisers")
    return out


def whirl_settings(case: Case, n: int) -> dict:
    """Validated ``[whirl]`` table: per-stabiliser damping arrays of length ``n``."""
    t = {} if case.whirl is None else case.whirl
    check_keys(t, WHIRL_FIELDS, "whirl")
    return {f.name: value(t, f, "whirl", n) if f.name in t else np.full(n, float(f.default)) for f in WHIRL_FIELDS}


def string_contact(case: Case) -> tuple[ContactLaw, dict]:
    """The wall law of a string case and where each value came from (``case`` / ``string default``)."""
    given = case.table.get("contact", {}) if isinstance(case.table, dict) else {}
    law = case.contact
    source = {}
    for key in [f.name for f in CONTACT_FIELDS]:
        source[key] = "case" if key in given else "default"
    over = {}
    for key, v in STRING_CONTACT_DEFAULTS.items():
        if key not in given:
            over[_CONTACT_ATTR[key]] = v
            source[key] = "string default"
    return replace(law, **over), source


def _hook_load(case: Case, hook_load_n: float | None) -> tuple[float, str]:
    if hook_load_n is not None:
        h = float(hook_load_n)
        if not math.isfinite(h):
            raise InputError("--hook-load", hook_load_n, "a finite hook load (N, kN or MN)")
        return h, "--hook-load"
    if case.hook_load_n is None:
        raise InputError("hook_load_n", None, "required for a string case: a top-level hook_load_n = ... (N) in "
                         "the case, or --hook-load (e.g. 2.1MN)")
    return float(case.hook_load_n), "hook_load_n"


def case_reduction(case: Case, hook_load_n: float | None = None,
                   stabilisers: int | None = None, form: str | None = None) -> tuple[StringReduction, DiscChain, dict]:
    """Reduce a string case: (reduction, chain before mode tuning, validated settings).

    ``hook_load_n``, ``stabilisers`` and ``form`` override the case (CLI options).
    """
    if case.kind != "string":
        raise InputError("CASE", case.name, "a drill-string case (with a [string] table)")
    st = stabiliser_settings(case, stabilisers)
    if form is not None:
        if form not in FORMS:
            raise InputError("--form", form, f"one of {', '.join(FORMS)}")
        st["form"] = form
    n = st["count"]
    wh = whirl_settings(case, n)
    h, hfield = _hook_load(case, hook_load_n)
    red = reduce_string(case.string, h, depths_m=st["depths_m"], count=n, form=st["form"],
                        geometric=st["geometric"], stabiliser_mass_kg=st["mass_kg"],
                        stabiliser_polar_inertia_kg_m2=st["polar_inertia_kg_m2"], field_=hfield)
    contact, source = string_contact(case)
    chain = chain_from_reduction(
        red, eccentric_mass_kg=st["eccentric_mass_kg"], eccentricity_m=st["eccentricity_m"],
        phase_rad=st["phase_rad"], clearance_m=st["clearance_m"], radius_m=st["radius_m"],
        lateral_damping_n_s_per_m=wh["lateral_damping_n_s_per_m"],
        torsional_damping_n_m_s_per_rad=wh["torsional_damping_n_m_s_per_rad"], contact=contact,
        names=st["names"])
    st.update(wh)
    st["contact_source"] = source
    st["hook_load_source"] = hfield
    return red, chain, st


def reduction_attrs(red: StringReduction, chain: DiscChain, settings: dict, top_speed_hz: float = 0.04) -> dict:
    """Dataset attrs (str, int, float, 1-D float arrays only) recording every modelling choice.

    ``top_speed_hz`` is the speed of the penetration estimate (the case's sweep stop).
    """
    c = chain.contact
    lat = lateral_modes(chain)
    tor = torsional_modes(chain)
    pen = rolling_penetration(chain, top_speed_hz)
    choices = [
        f"stabiliser depths: {red.depths_rule}"
        + (" z_i = i L/(N+1)" if red.depths_rule == "equally spaced" else "") + ", exact FE nodes",
        "lumped lateral mass = rho_s A over the lateral tributary interval (half-spans; the half-spans next to "
        "pinned ends go to the supports) + stabiliser mass; the eccentric mass is part of it (M = lumped - m)",
        f"lateral stiffness: {red.form}"
        + (" (Guyan: K_mm - K_ms K_ss^-1 K_sm of K_e + K_g(H), all other DOFs slaves)" if red.form == "condensed"
           else " (paper Eq. 19: mean axial force / span length, taut string, no bending)"),
        "torsion: GJ/l shaft springs in series, drive at the top, bit end free; J = rho_s J_p over the torsional "
        "tributary interval (bottom disc to the bit) + stabiliser",
        "R = string outer radius at the stabiliser unless given",
        f"contact: k_s = {c.stiffness:g} N/m ({settings['contact_source']['stiffness_n_per_m']}), "
        f"c_s = {c.damping:g} N s/m ({settings['contact_source']['damping_n_s_per_m']}), mu_d = {c.friction:g}, "
        f"V_0 = {c.slip_velocity:g} m/s ({settings['contact_source']['slip_velocity_m_per_s']})",
    ]
    info = red.as_dict()
    info["settings"] = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in settings.items()}
    attrs = {
        "case_kind": "string",
        "reduction_form": red.form,
        "geometric_stiffness": red.geometric,
        "hook_load_n": red.hook_load_n,
        "hook_load_source": settings.get("hook_load_source", ""),
        "min_hook_load_n": red.min_hook_load_n,
        "hook_load_over_min": red.hook_load_n / red.min_hook_load_n,
        "string_weight_n": red.string_weight_n,
        "neutral_point_m": red.neutral_point_m,
        "weight_on_bit_n": red.string_weight_n - red.hook_load_n,
        "fe_elements": red.n_elements,
        "stabiliser_count": red.n,
        "stabiliser_depths_m": red.depths_m.astype(float),
        "stabiliser_depths_rule": red.depths_rule,
        "stabiliser_axial_force_n": red.axial_force_n.astype(float),
        "lumped_mass_kg": red.lateral_mass_kg.astype(float),
        "lumped_polar_inertia_kg_m2": red.polar_inertia_kg_m2.astype(float),
        "lumped_hz": np.asarray(lat.frequencies_hz, dtype=float),
        "fe_hz": red.fe_hz.astype(float),
        "torsional_hz": np.asarray(tor.frequencies_hz, dtype=float),
        "eccentric_mass_given_kg": np.asarray(settings["eccentric_mass_kg"], dtype=float),
        "eccentricity_given_m": np.asarray(settings["eccentricity_m"], dtype=float),
        "wall_stiffness_source": settings["contact_source"]["stiffness_n_per_m"],
        "rolling_penetration_estimate_over_clearance": pen,
        "rolling_penetration_estimate_speed_hz": float(top_speed_hz),
        "modelling_choices": "; ".join(choices),
        "reduction_json": json.dumps(info, sort_keys=True),
    }
    return attrs


def rolling_penetration(chain: DiscChain, speed_hz: float) -> float:
    r"""Largest estimated wall penetration / clearance in rolling backward whirl at ``speed_hz``.

    The orbit of radius :math:`\delta` at the rolling whirl speed :math:`(R/\delta)\Omega`
    needs the centripetal force :math:`F_n \approx \tilde M (R\Omega)^2/\delta` (N) (an
    upper estimate: the string's own restoring force helps), so
    :math:`p/\delta = \tilde M (R\Omega)^2 / (k_s \delta^2)`.
    """
    om = 2 * math.pi * speed_hz
    R, d = np.asarray(chain.radius), np.asarray(chain.clearance)
    return float(np.max(chain.lateral_mass * (R * om) ** 2 / (chain.contact.stiffness * d**2)))


def reduced_chain(case: Case, hook_load_n: float | None = None,
                  stabilisers: int | None = None) -> tuple[DiscChain, dict]:
    """The disc chain of a string case and the attrs describing the reduction.

    Used by :func:`drillwhirl.sweep.study.case_chain`.  ``hook_load_n`` (N) and
    ``stabilisers`` override the case.  The unbalance is tuned to
    ``[excitation] excite_mode`` when the case gives one.

    Raises
    ------
    InputError
        For bad ``[stabilisers]``/``[whirl]`` entries, a missing hook load, or a hook load at
        which the string is buckled (naming the minimum hook load).
    """
    red, chain, st = case_reduction(case, hook_load_n, stabilisers)
    if case.excite_mode is not None:
        chain = tune_to_mode(chain, case.excite_mode)
    attrs = reduction_attrs(red, chain, st, max(case.sweep.start_hz, case.sweep.stop_hz))
    return chain, attrs
