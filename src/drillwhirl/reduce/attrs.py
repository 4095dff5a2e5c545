r"""Dataset attributes of a string reduction: every modelling choice, and the penetration
estimate of rolling whirl."""
from __future__ import annotations

import json
import math

import numpy as np

from ..model.chain import DiscChain
from ..model.modes import lateral_modes, torsional_modes
from .reduction import StringReduction

__all__ = ["reduction_attrs", "rolling_penetration"]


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
        "pinned ends go to the supports) + stabiliser mass; the eccentric mass is part of it (M = lumped - m) and "
        "of the polar inertia (J = J_lumped - m e^2); mode tuning scales the eccentric masses at the given e "
        "(m e pattern of the mass-weighted mode shape, total m e kept), so e <= R",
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
        "lumped_hz": np.asarray(lat.frequency_hz, dtype=float),
        "fe_hz": red.fe_hz.astype(float),
        "torsional_hz": np.asarray(tor.frequency_hz, dtype=float),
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
