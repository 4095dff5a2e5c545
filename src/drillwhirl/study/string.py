r"""String cases as disc chains: the case's ``[stabilisers]``, ``[whirl]``, ``[contact]`` and
hook load applied to the reduction of :mod:`drillwhirl.reduce`.

``[contact]`` keys that a string case does not give take the string defaults declared on
:class:`~drillwhirl.contact.wall.ContactLaw` (1e5 N/m is meaningless for lumped masses of
15--65 t); ``[excitation] excite_mode`` tunes the unbalance pattern to that lateral mode after the
reduction, carried by the eccentric masses at the case's eccentricity
(:func:`drillwhirl.reduce.unbalance.tune_string_to_mode`).
"""
from __future__ import annotations

import math

from ..case.case import Case
from ..errors import InputError
from ..model.chain import DiscChain
from ..reduce.attrs import reduction_attrs
from ..reduce.condense import FORMS
from ..reduce.reduction import StringReduction, chain_from_reduction, reduce_string
from ..reduce.unbalance import tune_string_to_mode

__all__ = ["case_reduction", "reduced_chain"]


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
    st = case.stabilisers.resolved(stabilisers)
    if form is not None:
        if form not in FORMS:
            raise InputError("--form", form, f"one of {', '.join(FORMS)}")
        st["form"] = form
    n = st["count"]
    wh = case.whirl.values(n)
    h, hfield = _hook_load(case, hook_load_n)
    red = reduce_string(case.string, h, depths_m=st["depths_m"], count=n, form=st["form"],
                        geometric=st["geometric"], stabiliser_mass_kg=st["mass_kg"],
                        stabiliser_polar_inertia_kg_m2=st["polar_inertia_kg_m2"], field_=hfield)
    chain = chain_from_reduction(
        red, eccentric_mass_kg=st["eccentric_mass_kg"], eccentricity_m=st["eccentricity_m"],
        phase_rad=st["phase_rad"], clearance_m=st["clearance_m"], radius_m=st["radius_m"],
        lateral_damping_n_s_per_m=wh["lateral_damping_n_s_per_m"],
        torsional_damping_n_m_s_per_rad=wh["torsional_damping_n_m_s_per_rad"], contact=case.contact,
        names=st["names"])
    st.update(wh)
    st["contact_source"] = case.contact_source()
    st["hook_load_source"] = hfield
    return red, chain, st


def reduced_chain(case: Case, hook_load_n: float | None = None,
                  stabilisers: int | None = None, excite_mode: int | None = None) -> tuple[DiscChain, dict]:
    """The disc chain of a string case and the attrs describing the reduction.

    ``hook_load_n`` (N), ``stabilisers`` and ``excite_mode`` override the case.  The
    unbalance is tuned to that mode (or ``[excitation] excite_mode``) with the pattern in
    the eccentric masses at the case's eccentricity
    (:func:`~drillwhirl.reduce.unbalance.tune_string_to_mode`).

    Raises
    ------
    InputError
        For bad ``[stabilisers]``/``[whirl]`` entries, a missing hook load, or a hook load at
        which the string is buckled (naming the minimum hook load).
    """
    red, chain, st = case_reduction(case, hook_load_n, stabilisers)
    mode = excite_mode if excite_mode is not None else case.excite_mode
    if mode is not None:
        chain = tune_string_to_mode(chain, mode, st["eccentricity_m"])
    attrs = reduction_attrs(red, chain, st, max(case.sweep.start_hz, case.sweep.stop_hz))
    return chain, attrs
