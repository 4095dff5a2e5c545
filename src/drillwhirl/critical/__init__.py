"""Critical rotary speeds of a BHA: modes about the static state, excitation orders,
critical rpm, safe windows and sweeps over weight on bit (the drillers' chart).

* :mod:`~drillwhirl.critical.modes` -- lateral modes about the static state (support
  conventions), axial and torsional modes;
* :mod:`~drillwhirl.critical.orders` -- the excitations;
* :mod:`~drillwhirl.critical.speeds` -- critical speeds, bands to avoid, safe windows;
* :mod:`~drillwhirl.critical.analysis` -- :func:`critical_speeds`, :func:`critical_sweep`;
* :mod:`~drillwhirl.critical.dataset` -- the sweep as an xarray Dataset.
"""
from .analysis import DEFAULT_RPM, CriticalSpeeds, check_rpm_range, critical_speeds, critical_sweep
from .modes import BhaModes, bha_axial_modes, bha_lateral_modes, lateral_supports, bha_torsional_modes
from .orders import Excitation, excitations
from .speeds import avoid_bands, critical_rpm_table, safe_mask, safe_windows

__all__ = ["DEFAULT_RPM", "CriticalSpeeds", "Excitation", "BhaModes", "avoid_bands", "bha_axial_modes", "check_rpm_range",
           "critical_rpm_table", "critical_speeds", "critical_sweep", "excitations", "bha_lateral_modes",
           "lateral_supports", "safe_mask", "safe_windows", "bha_torsional_modes"]
