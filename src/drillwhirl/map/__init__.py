"""Operating maps (rotary speed × hook load or another case parameter) computed cell by
cell on Dask; see :mod:`drillwhirl.map.run`."""
from .analysis import backward_any, backward_speed_range, coexistence, safe_intervals
from .cells import CellStore, CellTask, run_cell
from .params import PARAMETERS, MapParameter, get_parameter, parse_param_option, parse_speeds
from .run import MapSpec, assemble, build_tasks, cells_path, compute_cells, default_dwell_s, open_client, run_map

__all__ = ["PARAMETERS", "CellStore", "CellTask", "MapParameter", "MapSpec", "assemble", "backward_any",
           "backward_speed_range", "build_tasks", "cells_path", "coexistence", "compute_cells", "default_dwell_s",
           "get_parameter", "open_client", "parse_param_option", "parse_speeds", "run_cell", "run_map",
           "safe_intervals"]
