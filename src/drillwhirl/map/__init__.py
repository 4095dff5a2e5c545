"""Operating maps (rotary speed × hook load or another case parameter) computed cell by
cell on Dask: the grid and tasks (:mod:`.spec`), one cell and the cell store
(:mod:`.cells`), execution (:mod:`.execute`), the Dataset (:mod:`.dataset`), reading maps
(:mod:`.analysis`); :func:`run_map` does it all."""
from .analysis import backward_any, backward_speed_range, coexistence, safe_intervals
from .cells import CellStore, CellTask, run_cell
from .dataset import map_dataset
from .execute import compute_cells
from .predicted import add_prediction, predicted_map
from .params import PARAMETERS, MapParameter, get_parameter, parse_param_option, parse_speeds
from .run import cells_path, run_map
from .spec import MapSpec, build_tasks, default_dwell_s

__all__ = ["PARAMETERS", "CellStore", "CellTask", "MapParameter", "MapSpec", "backward_any",
           "backward_speed_range", "build_tasks", "cells_path", "coexistence", "compute_cells", "default_dwell_s",
           "get_parameter", "add_prediction", "map_dataset", "predicted_map", "parse_param_option", "parse_speeds", "run_cell", "run_map",
           "safe_intervals"]
