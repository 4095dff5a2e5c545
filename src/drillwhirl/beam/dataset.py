"""Beam results as an :class:`xarray.Dataset`, and lossless netCDF round trips.

Dimensions ``hook_load`` (N), ``mode`` (1, 2, ...) and ``z`` (sample points along the
string: every node plus ``points_per_element - 1`` interior points per element, at which
the Hermite interpolation gives the exact finite-element deflection).

Variables (each with ``units`` and ``long_name``):

============================  ====================  ==============================
name                          dims                  meaning
============================  ====================  ==============================
``frequency_hz``              hook_load, mode       signed bending frequency, Hz
``omega_squared``             hook_load, mode       eigenvalue omega^2, rad^2/s^2
``mode_shape``                hook_load, mode, z    lateral deflection, max abs = 1,
                                                    largest-magnitude entry positive
``axial_force_n``             hook_load, z          N(z), tension positive
``neutral_point_m``           hook_load             depth of N = 0 (NaN if none)
``weight_on_bit_n``           hook_load             -N(L)
``weight_n``                  --                    (buoyed) string weight
``min_hook_load_n``           --                    H_min (first frequency = 0)
``is_node``                   z                     1 at mesh nodes, 0 inside elements
============================  ====================  ==============================

Coordinates: ``hook_load`` (N), ``mode``, ``z_m(z)`` depth (m).  ``attrs`` hold only
strings and numbers: ``drillwhirl_kind = "beam"``, the settings, and ``string_toml``
(the full ``[string]`` table) so :func:`string_from_dataset` rebuilds the input.
"""
from __future__ import annotations

import tomllib
from typing import Iterable

import numpy as np
import tomli_w
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from .analysis import build_parts, frequency_sweep, min_hook_load
from .axial import axial_force, neutral_point, string_weight, weight_above
from .elements import hermite_shape
from .meshing import Mesh
from .string import DrillString, string_from_table, string_to_table

__all__ = [
    "sample_matrix",
    "beam_dataset",
    "string_from_dataset",
]


def sample_matrix(m: Mesh, points_per_element: int = 4) -> tuple[NDArray, NDArray, NDArray]:
    """Hermite interpolation from all DOFs to sample depths.

    Returns ``(S, z, is_node)``: ``S`` of shape (n_samples, n_dofs) with ``w(z) = S q``,
    the sample depths ``z`` (m) and a 0/1 node flag.
    """
    p = int(points_per_element)
    xi = np.arange(p) / p
    rows, zs, node = [], [], []
    dofs = m.element_dofs
    for e in range(m.n_elements):
        n = hermite_shape(xi, m.element_length[e])
        r = np.zeros((p, m.n_dofs))
        r[:, dofs[e]] = n
        rows.append(r)
        zs.append(m.z_nodes[e] + xi * m.element_length[e])
        node.append((np.arange(p) == 0).astype(np.int8))
    last = np.zeros((1, m.n_dofs))
    last[0, m.dof_index[-1, 0]] = 1.0
    rows.append(last)
    zs.append(m.z_nodes[-1:])
    node.append(np.ones(1, dtype=np.int8))
    return np.vstack(rows), np.concatenate(zs), np.concatenate(node)


def _normalise(w: NDArray) -> NDArray:
    """Scale each shape (last axis) to max |w| = 1 with its largest-magnitude entry > 0."""
    idx = np.argmax(np.abs(w), axis=-1)
    peak = np.take_along_axis(w, idx[..., None], axis=-1)
    peak = np.where(peak == 0.0, 1.0, peak)
    return w / peak


def beam_dataset(
    string: DrillString,
    hook_loads: ArrayLike,
    n_modes: int = 5,
    *,
    geometric: str = "exact",
    elements: int | None = None,
    extra_nodes_m: Iterable[float] | None = None,
    points_per_element: int = 4,
    case: str = "",
) -> xr.Dataset:
    """Frequencies, mode shapes and axial force over ``hook_loads`` as a Dataset.

    Parameters
    ----------
    string : DrillString
    hook_loads : array_like (n_h,)
        Hook loads (N).
    n_modes : int
        Number of bending modes.
    geometric : {"exact", "averaged"}
    elements, extra_nodes_m : optional
        Mesh options.
    points_per_element : int
        Samples per element for ``z`` (1 = nodes only).
    case : str
        Case name or path, stored in ``attrs["case"]``.
    """
    if isinstance(points_per_element, bool) or not isinstance(points_per_element, int) \
            or points_per_element < 1:
        raise InputError("points_per_element", points_per_element, "an integer >= 1")
    parts = build_parts(string, geometric=geometric, elements=elements,
                        extra_nodes_m=extra_nodes_m)
    modes = frequency_sweep(None, hook_loads, n_modes, parts=parts)
    m = parts.mesh
    s, z, is_node = sample_matrix(m, points_per_element)
    shapes = _normalise(np.einsum("zd,hdk->hkz", s, modes.vectors))
    h = modes.hook_load_n
    hmin = min_hook_load(parts=parts)
    npt = np.array([np.nan if (v := neutral_point(m.string, x)) is None else v for x in h])
    weight = string_weight(m.string)
    st = m.string
    table = string_to_table(st)
    ds = xr.Dataset(
        data_vars=dict(
            frequency_hz=(("hook_load", "mode"), modes.frequency_hz, dict(
                units="Hz", long_name="bending natural frequency (negative: unstable, omega^2 < 0)")),
            omega_squared=(("hook_load", "mode"), modes.omega2, dict(
                units="rad^2 s^-2", long_name="eigenvalue omega^2 of (K, M)")),
            mode_shape=(("hook_load", "mode", "z"), shapes, dict(
                units="1", long_name="lateral deflection, normalised to max |w| = 1, peak positive")),
            axial_force_n=(("hook_load", "z"), np.atleast_2d(axial_force(st, h, z)), dict(
                units="N", long_name="axial force, tension positive")),
            neutral_point_m=(("hook_load",), npt, dict(
                units="m", long_name="depth of the neutral point (N = 0), NaN if none")),
            weight_on_bit_n=(("hook_load",), weight - h, dict(
                units="N", long_name="weight on bit, -N at the bottom (compression positive)")),
            weight_n=((), weight, dict(units="N", long_name="buoyed weight of the string")),
            min_hook_load_n=((), hmin, dict(
                units="N", long_name="minimum hook load (first frequency reaches zero)")),
            weight_above_n=(("z",), weight_above(st, z), dict(
                units="N", long_name="weight of the string above z")),
            is_node=(("z",), is_node, dict(units="1", long_name="1 at mesh nodes, 0 inside elements")),
        ),
        coords=dict(
            hook_load=("hook_load", h, dict(units="N", long_name="hook load")),
            mode=("mode", np.arange(1, modes.omega2.shape[1] + 1), dict(
                units="1", long_name="mode number")),
            z_m=("z", z, dict(units="m", long_name="depth below the top")),
        ),
        attrs=dict(
            drillwhirl_kind="beam",
            title="drillwhirl beam: bending frequencies of a drill string under hook load",
            case=str(case),
            geometric_stiffness=parts.geometric,
            n_elements=int(m.n_elements),
            n_nodes=int(m.n_nodes),
            points_per_element=int(points_per_element),
            length_m=float(st.length_m),
            gravity_m_s2=float(st.gravity_m_s2),
            fluid_density_kg_m3=float(st.fluid_density_kg_m3),
            top_bc=st.top,
            bottom_bc=st.bottom,
            section_names="; ".join(x.name for x in st.sections),
            section_length_m=np.array([x.length_m for x in st.sections]),
            section_top_m=np.array(st.section_tops_m),
            section_elements=np.array(st.element_counts, dtype=np.int64),
            node_z_m=m.z_nodes.copy(),
            extra_nodes_m=np.array([] if extra_nodes_m is None else list(extra_nodes_m), dtype=float),
            string_toml=tomli_w.dumps({"string": table}),
            sign_convention="tension positive; z down from the top; frequency < 0 means omega^2 < 0",
        ),
    )
    return ds


def string_from_dataset(ds: xr.Dataset) -> DrillString:
    """Rebuild the :class:`DrillString` stored in ``ds.attrs["string_toml"]``."""
    return string_from_table(tomllib.loads(ds.attrs["string_toml"])["string"])
