"""Speed programmes on a disc chain: the programme (steps, ramps, holds), run options, the
runner (state hand-over, per-step reductions, checkpoints), the sweep Dataset and
independent sweeps on worker processes."""
from .dataset import build_dataset, chain_parameters
from .options import RunOptions
from .parallel import run_jobs
from .programme import DIRECTIONS, SpeedStep, SweepSpec, hold, ramp, stepped
from .reductions import STEP_VARS
from .runner import run_programme

__all__ = ["DIRECTIONS", "STEP_VARS", "RunOptions", "SpeedStep", "SweepSpec", "build_dataset", "chain_parameters",
           "hold", "ramp", "run_jobs", "run_programme", "stepped"]
