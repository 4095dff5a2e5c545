"""Private helpers: the one place that reads names of lower layers that may change.

* :func:`mode_frequencies_hz` reads the natural frequencies of a
  :class:`drillwhirl.model.modes.Modes` object (the attribute is ``frequencies_hz`` today
  and may become ``frequency_hz``); every module of :mod:`drillwhirl.theory` goes through
  it, so a rename is a one-line fix here.
* The regime codes of :data:`drillwhirl.regime.classify.REGIMES` and the default
  thresholds of its ``RegimeThresholds``.  The theory layer sits below ``regime`` in the
  one-way layering and may not import it, so the numbers are repeated here;
  ``tests/test_theory_screen.py`` checks that they agree with the classifier.
"""
from __future__ import annotations

import numpy as np

from ..model.chain import DiscChain
from ..model.modes import lateral_modes

#: Regime codes shared with :mod:`drillwhirl.regime.classify` (checked by the tests).
UNDETERMINED, NO_CONTACT, IMPACTS, FORWARD_RUB, BACKWARD_ROLLING, BACKWARD_SLIPPING, STICK_SLIP = range(-1, 6)
REGIME_NAMES = {-1: "undetermined", 0: "no_contact", 1: "impacts", 2: "forward_rub", 3: "backward_rolling",
                4: "backward_slipping", 5: "stick_slip"}

#: Default thresholds of ``RegimeThresholds`` used to call a predicted backward whirl
#: rolling (3) or slipping (4): slip ratio V/(Ω R) ≤ 0.1 and |κ − 1| ≤ 0.1.
ROLLING_SLIP_RATIO = 0.1
ROLLING_WHIRL_TOLERANCE = 0.1


def mode_frequencies_hz(modes) -> np.ndarray:
    """Natural frequencies [Hz] of a ``Modes`` object, whatever the attribute is called."""
    f = getattr(modes, "frequency_hz", None)
    if f is None:
        f = modes.frequencies_hz
    return np.asarray(f, dtype=float)


def lateral_frequencies_hz(chain: DiscChain) -> np.ndarray:
    """Lateral natural frequencies [Hz] of the chain without contact (ascending)."""
    return mode_frequencies_hz(lateral_modes(chain))


def lateral_shapes(chain: DiscChain) -> np.ndarray:
    """Lateral mode shapes (columns, max |φ| = 1, largest entry positive)."""
    return np.asarray(lateral_modes(chain).shapes, dtype=float)
