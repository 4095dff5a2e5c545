"""Shared fixtures of the physics suite.

The expensive fixture is the coarse mode-1 study (``mode1_updown``): the paper's run-up
and run-down 0.096 -> 0.4 Hz with 4x the paper's speed step (0.0064 Hz instead of
0.0016 Hz), 500 s dwell, default rk4 with the automatic step.  It is computed once per
session and shared by the whirl, friction, V_0 and netCDF tests (about 20 s on 2 cores).
"""
from __future__ import annotations

import pytest

MODE1_STEP_HZ = 0.0064


@pytest.fixture(scope="session")
def paper_case():
    from drillwhirl.case import load_case

    return load_case("paper-two-disc")


@pytest.fixture(scope="session")
def paper_chain(paper_case):
    """Table 1 chain as loaded from the preset (unbalance tuned to mode 1)."""
    return paper_case.chain


@pytest.fixture(scope="session")
def conservative_chain(paper_chain):
    """The Table 1 chain with every damper, the friction and the drive spring off (its
    energy is conserved: the energy tests of rk4, rk4r and rk4w)."""
    import numpy as np

    from drillwhirl.model.chain import chain_stiffness

    return paper_chain.with_(lateral_damping=np.zeros(2), torsional_damping=np.zeros(2),
                             torsional_stiffness=chain_stiffness([0.0, 0.0], [0.5])).with_contact(damping=0.0, friction=0.0)


@pytest.fixture(scope="session")
def mode1_updown(paper_case):
    """Coarse mode-1 study (run-up then run-down), the sweep Dataset."""
    from drillwhirl.sweep.programme import SweepSpec
    from drillwhirl.study import run_case_sweep

    spec = SweepSpec(start_hz=0.096, stop_hz=0.4, step_hz=MODE1_STEP_HZ, dwell_s=500.0, direction="up-down")
    return run_case_sweep(paper_case, excite_mode=1, spec=spec)
