"""The user's bottom-hole assembly and hole (case kind "bha").

* :mod:`~drillwhirl.bha.fields` -- values with units (pint), rounding, linear weights;
* :mod:`~drillwhirl.bha.components` -- :class:`Component` (``[[components]]``);
* :mod:`~drillwhirl.bha.settings` -- :class:`Well`, :class:`Operation`, :class:`ModelSettings`;
* :mod:`~drillwhirl.bha.loads` -- buoyancy, weights, masses per length, axial force;
* :mod:`~drillwhirl.bha.bha` -- :class:`Bha`, :func:`bha_from_table`;
* :mod:`~drillwhirl.bha.mesh` -- joints and the beam sections (:class:`BhaBeam`);
* :mod:`~drillwhirl.bha.summary` -- what ``drillwhirl bha --json`` prints.
"""
from .bha import BHA_KEYS, Bha, bha_from_table, bha_to_table
from .components import KINDS, Component
from .fields import G_N, linear_mass, quantity
from .loads import axial_force, buoyed_weight_per_length, neutral_point
from .mesh import BhaBeam, Joint, bha_beam, joints
from .settings import ModelSettings, Operation, Well
from .summary import bha_summary

__all__ = ["BHA_KEYS", "Bha", "BhaBeam", "Component", "G_N", "Joint", "KINDS", "ModelSettings", "Operation", "Well",
           "axial_force", "bha_beam", "bha_from_table", "bha_summary", "bha_to_table", "buoyed_weight_per_length",
           "joints", "linear_mass", "neutral_point", "quantity"]
