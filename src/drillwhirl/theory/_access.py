"""Private helpers: the modal quantities of a chain in the form the theory modules use."""
from __future__ import annotations

import numpy as np

from ..model.chain import DiscChain
from ..model.modes import lateral_modes

__all__ = ["lateral_frequencies_hz", "lateral_shapes"]


def lateral_frequencies_hz(chain: DiscChain) -> np.ndarray:
    """Lateral natural frequencies [Hz] of the chain without contact (ascending)."""
    return np.asarray(lateral_modes(chain).frequency_hz, dtype=float)


def lateral_shapes(chain: DiscChain) -> np.ndarray:
    """Lateral mode shapes (columns, max |φ| = 1, largest entry positive)."""
    return np.asarray(lateral_modes(chain).shapes, dtype=float)
