"""Reduction of the finite-element drill string to an N-stabiliser disc chain (§3.1).

One concept per module:

* :mod:`~drillwhirl.reduce.stations` -- stabiliser depths (default equally spaced) and
  tributary intervals;
* :mod:`~drillwhirl.reduce.lumping` -- exact integrals of section properties (mass,
  polar inertia, torsional compliance);
* :mod:`~drillwhirl.reduce.condense` -- lateral stiffness: Guyan condensation of
  K_e + K_g(H), or the paper's nearest-neighbour Eq. 19;
* :mod:`~drillwhirl.reduce.torsion` -- torsional chain (drive at the top, free bit);
* :mod:`~drillwhirl.reduce.checks` -- buckling (definiteness) check, chain frequencies;
* :mod:`~drillwhirl.reduce.reduction` -- :func:`reduce_string`, :class:`StringReduction`,
  :func:`chain_from_reduction`;
* :mod:`~drillwhirl.reduce.case` -- ``[stabilisers]``/``[whirl]`` tables,
  :func:`reduced_chain` for string cases;
* :mod:`~drillwhirl.reduce.onset` -- contact onset time/speed/order per stabiliser;
* :mod:`~drillwhirl.reduce.outputs` -- :func:`add_string_outputs` for string sweeps.

See ``docs/reduce.md``.
"""
from .checks import chain_frequencies_hz, check_not_buckled
from .condense import FORMS, condensed_stiffness, nearest_neighbour_stiffness, static_condensation
from .onset import contact_onsets
from .outputs import add_string_outputs, modal_outputs
from .reduction import StringReduction, chain_from_reduction, reduce_string
from .stations import DEFAULT_COUNT, default_depths

__all__ = [
    "DEFAULT_COUNT",
    "FORMS",
    "StringReduction",
    "add_string_outputs",
    "chain_frequencies_hz",
    "chain_from_reduction",
    "check_not_buckled",
    "condensed_stiffness",
    "contact_onsets",
    "default_depths",
    "modal_outputs",
    "nearest_neighbour_stiffness",
    "reduce_string",
    "static_condensation",
]
