r"""Extra outputs of a string sweep: contact onset per stabiliser and the chain's modes.

:func:`add_string_outputs` is what :func:`drillwhirl.sweep.study.run_case_sweep` calls
after the run of a string case.  It reads only the Dataset (the chain parameters are in
``attrs["parameters_json"]``), so it also works on a file written earlier.

Added variables: those of :func:`drillwhirl.reduce.onset.contact_onsets` over ``disc`` and,
over a new dimension ``mode`` (1-based), ``lateral_mode_hz(mode)``,
``lateral_mode_shape(mode, disc)`` (max |φ| = 1, largest entry positive) and
``modal_participation(mode)`` -- the share :math:`|f_r| / \sum_s |f_s|` of each lateral mode
in the unbalance forcing :math:`f_r = \sum_i \phi_{r,i}\, m_i e_i\, e^{i\varphi_i}`
(mass-normalised modes).
"""
from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ..model.chain import DiscChain
from ..model.modes import lateral_modes, modal_participation
from .onset import contact_onsets

__all__ = ["chain_from_parameters", "modal_outputs", "add_string_outputs"]

_KEYS = ("mass", "eccentric_mass", "eccentricity", "phase", "polar_inertia", "lateral_damping",
         "torsional_damping", "radius", "clearance", "lateral_stiffness", "torsional_stiffness", "force_x", "force_y")


def chain_from_parameters(ds: xr.Dataset) -> DiscChain:
    """Rebuild the chain (contact law not needed) from ``attrs["parameters_json"]``."""
    p = json.loads(ds.attrs["parameters_json"])
    return DiscChain(**{k: np.asarray(p[k], dtype=float) for k in _KEYS}, names=tuple(p.get("names", ())))


def modal_outputs(ds: xr.Dataset) -> xr.Dataset:
    """Lateral modes and modal participation of the run's chain (dims ``mode``, ``disc``)."""
    chain = chain_from_parameters(ds)
    modes = lateral_modes(chain)
    part = modal_participation(chain)
    n = chain.n
    return xr.Dataset(
        {
            "lateral_mode_hz": (("mode",), np.asarray(modes.frequency_hz, dtype=float),
                                {"units": "Hz", "long_name": "lateral natural frequency of the chain (no contact)"}),
            "lateral_mode_shape": (("mode", "disc"), np.asarray(modes.shapes, dtype=float).T,
                                   {"units": "1", "long_name": "lateral mode shape (max |phi| = 1)"}),
            "modal_participation": (("mode",), np.asarray(part, dtype=float),
                                    {"units": "1", "long_name": "share of the mode in the unbalance forcing"}),
        },
        coords={"mode": ("mode", np.arange(1, n + 1), {"units": "1", "long_name": "lateral mode number"}),
                "disc": ds["disc"].values},
    )


def add_string_outputs(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with the contact-onset and modal variables added (attrs kept, a few added)."""
    on = contact_onsets(ds)
    mo = modal_outputs(ds)
    out = ds.assign({k: on[k] for k in on.data_vars})
    out = out.assign_coords(mode=mo["mode"])
    out = out.assign({k: mo[k] for k in mo.data_vars})
    out.attrs.update(ds.attrs)
    out.attrs.update(on.attrs)
    out.attrs["case_kind"] = ds.attrs.get("case_kind", "string")
    return out
