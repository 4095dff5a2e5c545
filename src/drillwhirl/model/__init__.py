"""The disc chain: its parameters, equations of motion (compiled right-hand side, exact
Jacobian, switching functions), observers, modes and mode tuning, initial states and the
explicit step's safety."""
from .chain import DiscChain, chain_stiffness
from .initial import KINDS as INITIAL_KINDS
from .initial import initial_state
from .modes import ChainModes, lateral_modes, modal_participation, torsional_modes, tune_to_mode
from .stability import StabilityReport, auto_time_step, check_time_step, stability_report

__all__ = ["INITIAL_KINDS", "ChainModes", "DiscChain", "StabilityReport", "auto_time_step", "chain_stiffness",
           "check_time_step", "initial_state", "lateral_modes", "modal_participation", "stability_report",
           "torsional_modes", "tune_to_mode"]
