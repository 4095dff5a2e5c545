"""Studies of a case, end to end: the case's chain (reduced for string cases), its sweep
with command-line overrides, and sweeps as jobs for worker processes."""
from .jobs import SweepJob, run_sweep_job
from .string import case_reduction, reduced_chain
from .sweep import case_chain, case_run_options, run_case_sweep, sweep_spec

__all__ = ["SweepJob", "case_chain", "case_reduction", "case_run_options", "reduced_chain", "run_case_sweep",
           "run_sweep_job", "sweep_spec"]
