"""Finite-element drill string under hook load (planar Euler--Bernoulli, Hermite).

Layers, each a small module:

* :mod:`~drillwhirl.beam.elements` -- element matrices, pure functions of section data;
* :mod:`~drillwhirl.beam.string` -- :class:`Section`, :class:`DrillString`, TOML parsing;
* :mod:`~drillwhirl.beam.meshing` -- nodes, elements, DOF numbering, exact extra nodes;
* :mod:`~drillwhirl.beam.axial` -- axial force N(z) = H - W(z), weight, neutral point;
* :mod:`~drillwhirl.beam.assembly` -- global matrices, boundary conditions,
  K(H) = Ke + Kg0 + H Kg1, :func:`assemble` for model reduction;
* :mod:`~drillwhirl.beam.analysis` -- frequencies, mode shapes, minimum hook load;
* :mod:`~drillwhirl.beam.dataset` -- xarray Dataset and netCDF.
"""
from .analysis import (
    StringModes,
    build_parts,
    frequency_sweep,
    lowest_eigenvalue,
    min_hook_load,
    natural_frequencies,
    signed_frequency_hz,
)
from .assembly import Assembled, Parts, assemble, assemble_parts
from .axial import (
    axial_force,
    neutral_point,
    string_weight,
    weight_above,
    weight_on_bit,
    weight_per_length,
)
from .dataset import beam_dataset, string_from_dataset
from .elements import (
    GEOMETRIC_CHOICES,
    geometric_matrix,
    geometric_matrix_averaged,
    geometric_matrix_exact,
    geometric_matrix_uniform,
    mass_matrix,
    stiffness_matrix,
)
from .meshing import Mesh, mesh
from .string import (
    BOUNDARY_CONDITIONS,
    DrillString,
    Section,
    string_from_table,
    string_to_table,
    with_elements,
)

__all__ = [
    "Assembled",
    "BOUNDARY_CONDITIONS",
    "DrillString",
    "GEOMETRIC_CHOICES",
    "Mesh",
    "StringModes",
    "Parts",
    "Section",
    "assemble",
    "assemble_parts",
    "axial_force",
    "beam_dataset",
    "build_parts",
    "frequency_sweep",
    "geometric_matrix",
    "geometric_matrix_averaged",
    "geometric_matrix_exact",
    "geometric_matrix_uniform",
    "lowest_eigenvalue",
    "mass_matrix",
    "mesh",
    "min_hook_load",
    "natural_frequencies",
    "neutral_point",
    "signed_frequency_hz",
    "stiffness_matrix",
    "string_from_dataset",
    "string_from_table",
    "string_to_table",
    "string_weight",
    "weight_above",
    "weight_on_bit",
    "weight_per_length",
    "with_elements",
]
