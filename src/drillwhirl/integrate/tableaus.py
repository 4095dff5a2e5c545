"""Butcher / Rosenbrock tableaus used by the integrators, and the registry of methods.

Every method is a named tableau that carries its declared (global) order and the order of
its embedded solution (:class:`ExplicitTableau`, :class:`RosenbrockTableau`);
:data:`TABLEAUS` maps the method names to them, and :data:`METHOD_ORDER` is derived from
it.  The declared orders are checked numerically in ``tests/test_core_integrators.py``.

The coefficients are plain float arrays so that the compiled kernels can bake the
explicit ones in as constants (:mod:`.steps`) or read the Rosenbrock ones by field name.
The Rosenbrock-W tableau is transformed once, here, into the form that needs
no Jacobian-vector products (Hairer & Wanner, *Solving ODEs II*, IV.7, Eq. 7.25):

.. math::

   \\Big(\\tfrac{1}{h\\gamma} I - W\\Big) U_i = f\\big(t + c_i h,\\; y_0 + \\textstyle\\sum_{j<i} a'_{ij} U_j\\big)
       + \\tfrac{1}{h} \\textstyle\\sum_{j<i} c'_{ij} U_j ,\\qquad
   y_1 = y_0 + \\textstyle\\sum_i m_i U_i ,

with :math:`a' = A\\Gamma^{-1}`, :math:`c' = \\mathrm{diag}(\\gamma^{-1}) - \\Gamma^{-1}`,
:math:`m = b\\Gamma^{-1}` and the embedded :math:`\\hat m = \\hat b\\Gamma^{-1}`.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class ExplicitTableau(NamedTuple):
    """Butcher tableau of an explicit Runge-Kutta method (and of its embedded solution)."""

    a: np.ndarray                 # stage coefficients a_ij (strictly lower triangular)
    b: np.ndarray                 # weights of the solution
    c: np.ndarray                 # stage times c_i
    e: np.ndarray | None          # error weights b_i - b̂_i (None: no embedded solution)
    order: int                    # declared global order of the solution
    embedded_order: int | None    # order of the embedded solution (None: fixed step only)


class RosenbrockTableau(NamedTuple):
    """Rosenbrock(-W) tableau in the transformed form above (read by field name in the
    kernels; Numba passes a named tuple of arrays and scalars as one struct)."""

    a: np.ndarray           # a'_ij: stage arguments y_0 + Σ_j a'_ij U_j
    c: np.ndarray           # c'_ij: the Σ_j c'_ij U_j / h terms
    m: np.ndarray           # m_i: solution weights
    e: np.ndarray           # m_i - m̂_i: error weights
    stage_c: np.ndarray     # c_i: stage times
    d: np.ndarray           # d_i: coefficients of h ∂f/∂t
    gamma: float            # γ: diagonal of Γ, the operator is (I - hγW)
    order: int              # declared global order of the solution
    embedded_order: int     # order of the embedded solution (sets the step-size exponent)


# --- Dormand & Prince 5(4) (FSAL, 7 stages) -------------------------------------------
DP5_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DP5_A = np.zeros((7, 7))
DP5_A[1, 0] = 1 / 5
DP5_A[2, :2] = [3 / 40, 9 / 40]
DP5_A[3, :3] = [44 / 45, -56 / 15, 32 / 9]
DP5_A[4, :4] = [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729]
DP5_A[5, :5] = [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]
DP5_A[6, :6] = [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]
DP5_B = DP5_A[6].copy()
DP5_BHAT = np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])
DP5_E = DP5_B - DP5_BHAT

# --- ROS34PW2 (Rang & Angermann 2005): Rosenbrock-W, order 3, embedded order 2, -------
# --- 4 stages, stiffly accurate, L-stable; the order holds for any W ≈ ∂f/∂y. ---------
ROS_GAMMA = 4.3586652150845900e-01
_A = np.zeros((4, 4))
_A[1, 0] = 8.7173304301691801e-01
_A[2, 0] = 8.4457060015369423e-01
_A[2, 1] = -1.1299064236397981e-01
_A[3, 2] = 1.0
_G = np.zeros((4, 4))
_G[1, 0] = -8.7173304301691801e-01
_G[2, 0] = -9.0338057013044082e-01
_G[2, 1] = 5.4180672388095326e-02
_G[3, 0] = 2.4212380706095346e-01
_G[3, 1] = -1.2232505839045147e00
_G[3, 2] = 5.4526025533510214e-01
_B = np.array([2.4212380706095346e-01, -1.2232505839045147e00, 1.5452602553351023e00, 4.3586652150845900e-01])
_BHAT = np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 5.0000000000000000e-01, 2.1793326075422950e-01])

_Gamma = _G + ROS_GAMMA * np.eye(4)
_Ginv = np.linalg.inv(_Gamma)
ROS_C = _A.sum(axis=1)                      # stage times c_i
ROS_A = _A @ _Ginv                          # a'_{ij}
ROS_CC = np.diag(1.0 / np.diag(_Gamma)) - _Ginv  # c'_{ij} (strictly lower)
ROS_M = _B @ _Ginv                          # m_i
ROS_E = (_B - _BHAT) @ _Ginv                # error weights m_i - m̂_i

# --- Rodas5P (Steinebach 2023): Rosenbrock, order 5, embedded 4, 8 stages, ----------
# --- stiffly accurate main and embedded solutions (error estimate = last increment). --
# Already in transformed form: (I/(hγ) − J) U_i = f(t+c_i h, y + Σ a_ij U_j) + Σ C_ij U_j / h + h d_i f_t.
RODAS5P_GAMMA = 0.21193756319429014
RODAS5P_A = np.zeros((8, 8))
RODAS5P_A[1, 0] = 3.0
RODAS5P_A[2, :2] = [2.849394379747939, 0.45842242204463923]
RODAS5P_A[3, :3] = [-6.954028509809101, 2.489845061869568, -10.358996098473584]
RODAS5P_A[4, :4] = [2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641]
RODAS5P_A[5, :5] = [-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256,
                    0.030198172008377946]
RODAS5P_A[6, :5] = RODAS5P_A[5, :5]
RODAS5P_A[6, 5] = 1.0
RODAS5P_A[7, :5] = RODAS5P_A[5, :5]
RODAS5P_A[7, 5] = 1.0
RODAS5P_A[7, 6] = 1.0
RODAS5P_C = np.zeros((8, 8))
RODAS5P_C[1, 0] = -14.155112264123755
RODAS5P_C[2, :2] = [-17.97296035885952, -2.859693295451294]
RODAS5P_C[3, :3] = [147.12150275711716, -1.41221402718213, 71.68940251302358]
RODAS5P_C[4, :4] = [165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306]
RODAS5P_C[5, :5] = [24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125,
                    -0.6610691825249471]
RODAS5P_C[6, :6] = [30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783,
                    -19.097331116725623, -28.087943162872662]
RODAS5P_C[7, :7] = [37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047,
                    -40.06618937091002, -54.66780262877968, -9.48861652309627]
RODAS5P_M = np.array([-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256,
                      0.030198172008377946, 1.0, 1.0, 1.0])
RODAS5P_E = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
RODAS5P_STAGE_C = np.array([0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716,
                            0.4288403609558664, 1.0, 1.0, 1.0])
RODAS5P_D = np.array([0.21193756319429014, -0.42387512638858027, -0.3384627126235924, 1.8046452872882734,
                      2.325825639765069, 0.0, 0.0, 0.0])

# ROS34PW2 in the same transformed form (d_i = Σ_j Γ_ij, the f_t coefficients)
ROS_D = _Gamma.sum(axis=1)

# --- the classical RK4 (fixed step; :func:`.steps._rk4_step` computes it in its textbook form)
RK4_A = np.zeros((4, 4))
RK4_A[1, 0] = 0.5
RK4_A[2, 1] = 0.5
RK4_A[3, 2] = 1.0

RK4 = ExplicitTableau(a=RK4_A, b=np.array([1 / 6, 1 / 3, 1 / 3, 1 / 6]), c=np.array([0.0, 0.5, 0.5, 1.0]), e=None,
                      order=4, embedded_order=None)
DP5 = ExplicitTableau(a=DP5_A, b=DP5_B, c=DP5_C, e=DP5_E, order=5, embedded_order=4)
ROS34PW2 = RosenbrockTableau(a=ROS_A, c=ROS_CC / 1.0, m=ROS_M, e=ROS_E, stage_c=ROS_C, d=ROS_D, gamma=ROS_GAMMA,
                             order=3, embedded_order=2)
RODAS5P = RosenbrockTableau(a=RODAS5P_A, c=RODAS5P_C, m=RODAS5P_M, e=RODAS5P_E, stage_c=RODAS5P_STAGE_C,
                            d=RODAS5P_D, gamma=RODAS5P_GAMMA, order=5, embedded_order=4)

TABLEAUS = {"rk4": RK4, "dopri5": DP5, "rosw3": ROS34PW2, "rodas5": RODAS5P, "rk4r": RK4, "rk4w": ROS34PW2}
"""The methods, by the name of ``SolverOptions.method``: the one registry (its order is
the order of ``METHODS`` in messages).  ``rk4r`` is RK4 with regime-aware steps
(multiples of the base step that the model allows, see
:func:`drillwhirl.integrate.fixed.run_rk4`): the same tableau.  ``rk4w`` is ``rk4r`` plus
ROS34PW2 W-steps in the model's contact frame where it allows them: its declared order is
the W steps' 3 (its RK4 steps have 4)."""

METHOD_ORDER = {name: tab.order for name, tab in TABLEAUS.items()}
"""Declared (global) order of each method; tested in ``tests/test_core_integrators.py``."""

GRID_METHODS = ("rk4", "rk4r", "rk4w")
"""The methods on a grid of base steps (the fixed-grid driver); the others are adaptive."""

ROSENBROCK_TABLEAUS = {name: tab for name, tab in TABLEAUS.items()
                       if isinstance(tab, RosenbrockTableau) and name not in GRID_METHODS}
"""The adaptive Rosenbrock methods."""
