"""drillwhirl: drillstring-borehole whirl simulation.

Lumped multi-disc rotor with mass unbalance, penalty contact and smoothed Coulomb
friction at the stabilisers, speed run-up/run-down with waterfall spectra, and a
finite-element drillstring whose bending stiffness depends on hook load and self-weight.

The user API, in the order of a study: load a case, look at its modes, run a speed
programme, map the regimes over speed and a parameter, the finite-element string with
its reduction onto stabilisers, and the user's own BHA (statics with wall contact,
critical rotary speeds).  Everything is SI inside (Hz for speeds); results are
xarray Datasets written to netCDF.

>>> import drillwhirl as dw
>>> case = dw.load_case("paper-two-disc")
>>> dw.lateral_modes(case.chain).frequency_hz.round(3).tolist()
[0.155, 0.712]
>>> case.contact.slip_velocity, case.run.solver.method
(0.01, 'rk4w')
>>> steps = dw.stepped(0.10, 0.12, 0.01, 200.0)
>>> [round(s.speed_hz, 6) for s in steps]
[0.1, 0.11, 0.12]
>>> string = dw.load_string("paper-drillstring")
>>> round(dw.min_hook_load(string) / 1e6, 3)
2.051
>>> bha = dw.load_case("bha-12.25in-tangent").bha
>>> [w["rpm"] > 0 for w in dw.critical_speeds(bha, rpm=(40, 220)).critical][:2]
[True, True]
"""
from ._numba_cache import configure as _configure_numba_cache
from ._version import __version__

_configure_numba_cache()

from .beam import DrillString, Section, StringModes, beam_dataset, frequency_sweep, min_hook_load  # noqa: E402
from .beam import natural_frequencies  # noqa: E402
from .bha import Bha, Component, ModelSettings, Operation, Well, bha_from_table, bha_summary  # noqa: E402
from .case import Case, case_from_table, load_case, load_string, preset_names  # noqa: E402
from .contact.wall import ContactLaw  # noqa: E402
from .critical import CriticalSpeeds, critical_speeds, critical_sweep  # noqa: E402
from .critical.dataset import critical_dataset  # noqa: E402
from .errors import DivergenceError, DrillwhirlError, DrillwhirlWarning, InputError, StabilityError  # noqa: E402
from .integrate.solver import SolverOptions  # noqa: E402
from .map import MapSpec, run_map  # noqa: E402
from .model.chain import DiscChain, chain_stiffness  # noqa: E402
from .model.modes import ChainModes, lateral_modes, modal_participation, torsional_modes, tune_to_mode  # noqa: E402
from .netcdf import open_dataset, write_dataset  # noqa: E402
from .reduce import StringReduction, chain_from_reduction, reduce_string  # noqa: E402
from .regime import RegimeThresholds, regimes  # noqa: E402
from .spectrum.averaged import SpectrumOptions  # noqa: E402
from .statics import StaticState, solve_statics, statics_sweep  # noqa: E402
from .study import case_chain, reduced_chain, run_case_sweep, sweep_spec  # noqa: E402
from .sweep.options import RunOptions  # noqa: E402
from .sweep.programme import SpeedStep, SweepSpec, hold, ramp, stepped  # noqa: E402
from .sweep.runner import run_programme  # noqa: E402

__all__ = [
    "__version__",
    # cases
    "Case", "case_from_table", "load_case", "load_string", "preset_names",
    # the disc chain and its modes
    "ContactLaw", "DiscChain", "chain_stiffness", "ChainModes", "lateral_modes", "torsional_modes",
    "modal_participation", "tune_to_mode",
    # running a programme
    "RunOptions", "SolverOptions", "SpectrumOptions", "SpeedStep", "SweepSpec", "hold", "ramp", "stepped",
    "run_programme", "case_chain", "run_case_sweep", "sweep_spec",
    # maps and regimes
    "MapSpec", "run_map", "RegimeThresholds", "regimes",
    # the finite-element string and its reduction
    "DrillString", "Section", "StringModes", "beam_dataset", "frequency_sweep", "min_hook_load",
    "natural_frequencies", "StringReduction", "chain_from_reduction", "reduce_string", "reduced_chain",
    # your own BHA: statics with wall contact and critical speeds
    "Bha", "Component", "ModelSettings", "Operation", "Well", "bha_from_table", "bha_summary", "StaticState",
    "solve_statics", "statics_sweep", "CriticalSpeeds", "critical_speeds", "critical_sweep", "critical_dataset",
    # result files and errors
    "open_dataset", "write_dataset", "DivergenceError", "DrillwhirlError", "DrillwhirlWarning", "InputError",
    "StabilityError",
]
