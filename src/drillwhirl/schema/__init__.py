"""Options declared once: unit, range, default and doc, read from files and the API alike.

An option is a field of a frozen dataclass declared with :func:`option`; the declaration
(an :class:`Option` in the field's metadata) is the only place that states its kind, SI
unit, allowed range, default, the key it has in a case file and its documentation.  The
dataclass default *is* the declared default, :meth:`Validated.from_table` reads a case-file
table through the same declarations, the CLI takes its choices from :func:`choices`, and
:meth:`Validated.__post_init__` validates values passed through the API with the same
rules.  So a default, a range or a list of choices cannot drift between the API, the case
files and the command line.

Naming: the attribute is the quantity's name in code (``slip_velocity``); its ``key`` is
the name in files -- case-file tables and Dataset attributes -- where the SI unit is
written into the name (``slip_velocity_m_per_s``) and a plain SI number is expected.
Options declared with ``strings=True`` (keys without a unit suffix, as in BHA cases) take
either a plain SI number or a string with a unit (``"8.5 in"``), converted by
:mod:`drillwhirl.units`.

Every failure is an :class:`~drillwhirl.errors.InputError` that names the dotted field
(``contact.slip_velocity_m_per_s``), the value and what is allowed, with units; unknown
keys get a "did you mean" suggestion.
"""
from .checks import check_keys, check_stiffness_matrix, did_you_mean, is_number
from .option import KINDS, REQUIRED, Option, choices, get_option, option, options
from .validated import Validated

__all__ = ["KINDS", "REQUIRED", "Option", "Validated", "check_keys", "check_stiffness_matrix", "choices",
           "did_you_mean", "get_option", "is_number", "option", "options"]
