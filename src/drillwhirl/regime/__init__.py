"""Whirl regimes per disc and step (no contact, impacts, forward rub, backward whirl
rolling or slipping, stick-slip) and a bending-severity indicator; see
:mod:`drillwhirl.regime.classify`."""
from .classify import (BACKWARD, CODES, DESCRIPTIONS, NAMES, REGIMES, SEVERITY_ORDER, RegimeThresholds,
                       add_regimes, bending, classify, regime_attrs, regime_counts, regimes, worst_regime)

__all__ = ["BACKWARD", "CODES", "DESCRIPTIONS", "NAMES", "REGIMES", "SEVERITY_ORDER", "RegimeThresholds",
           "add_regimes", "bending", "classify", "regime_attrs", "regime_counts", "regimes", "worst_regime"]
