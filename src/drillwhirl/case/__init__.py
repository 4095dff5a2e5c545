"""Case files and presets (validated at the edge; SI units)."""
from .case import Case, SweepSpec, load_case, preset_names, preset_text, read_case_text, run_options

__all__ = ["Case", "SweepSpec", "load_case", "preset_names", "preset_text", "read_case_text", "run_options"]
