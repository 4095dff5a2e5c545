r"""Lateral stiffness of the stabiliser chain from the finite-element string.

Two forms (``form``):

**condensed** (default) -- Guyan static condensation of the full FE stiffness
:math:`K = K_e + K_g(H)` (bending plus the geometric stiffness of the axial force at hook
load :math:`H`, free DOFs after the boundary conditions) onto the stabiliser
translations.  With the masters :math:`m` (deflections :math:`w` at the stabiliser nodes)
and every other DOF a slave :math:`s` (the other deflections and all rotations),

.. math::

    K_r = K_{mm} - K_{ms} K_{ss}^{-1} K_{sm} \quad (\mathrm{N/m}),

the exact static stiffness seen at the stabilisers when no load acts elsewhere: a full
symmetric :math:`N \times N` matrix (the string couples every stabiliser with every
other).  Because :math:`\det K = \det K_{ss} \det K_r` and, by Sylvester's law of
inertia, :math:`\mathrm{In}(K) = \mathrm{In}(K_{ss}) + \mathrm{In}(K_r)`, :math:`K_r` is
positive definite whenever :math:`K` is, and it loses definiteness at the FE minimum
hook load (as long as the string between stabilisers does not buckle on its own, i.e.
:math:`K_{ss} \succ 0`): the reduced chain buckles at the same hook load as the string.

**nearest-neighbour** -- the paper's route (§3.1, Eq. 18-19): each span between
consecutive points (the pinned ends count as fixed points) is one element whose end
rotations are slaves; condensing Eq. 18 gives Eq. 19,

.. math::

    K_{c(j)} = \frac{\bar f_j}{l_j}\begin{bmatrix}1 & -1\\ -1 & 1\end{bmatrix},
    \qquad \bar f_j = \frac{1}{l_j}\int_{\text{span } j} N(z)\,\mathrm{d}z,

where the bending part condenses to zero (a span with free end rotations turns as a
rigid body).  :math:`\bar f_j` is the exact mean of the axial force
:math:`N(z) = H - W(z)` over the span (the paper averages nodal forces; for a force
linear in :math:`z` they agree).  Assembled, this is the chain of Eq. 4: couplings
:math:`k_{c,j} = \bar f_j / l_j` between neighbours and ground springs from the two end
spans to a pinned/clamped support (no ground spring at a free end).  It is a taut
string: it has no bending stiffness and cannot buckle as a beam; in a compressed span
the coupling is negative.  Table 3's "k_c = 10 k_1n" could not be read and is not used.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..beam.assembly import Assembled
from ..beam.axial import weight_per_length
from ..beam.string import DrillString
from ..errors import InputError
from ..model.chain import chain_stiffness

__all__ = ["FORMS", "static_condensation", "condensed_stiffness", "mean_axial_force",
           "nearest_neighbour_stiffness"]

#: Forms of the lateral stiffness matrix.
FORMS = ("condensed", "nearest-neighbour")


def _sym(a: NDArray[np.float64]) -> NDArray[np.float64]:
    return 0.5 * (a + a.T)


def static_condensation(K: NDArray[np.float64], masters: NDArray[np.int64]) -> NDArray[np.float64]:
    r"""Guyan reduction :math:`K_{mm} - K_{ms} K_{ss}^{-1} K_{sm}` onto rows ``masters``.

    Parameters
    ----------
    K : ndarray (n, n)
        Symmetric stiffness.
    masters : ndarray of int (k,)
        Rows kept (in this order); all others are slaves.

    Returns
    -------
    ndarray (k, k)
        The condensed stiffness, symmetrised.  If :math:`K_{ss}` is singular the result
        is undefined and an :class:`InputError` is raised.
    """
    m = np.asarray(masters, dtype=np.int64)
    s = np.setdiff1d(np.arange(K.shape[0]), m)
    kmm = K[np.ix_(m, m)]
    if s.size == 0:
        return _sym(kmm.copy())
    kss = K[np.ix_(s, s)]
    ksm = K[np.ix_(s, m)]
    try:
        x = np.linalg.solve(kss, ksm)
    except np.linalg.LinAlgError:
        raise InputError("stabilisers", "...", "a string whose parts between stabilisers are not "
                         "singular (K_ss cannot be inverted)") from None
    return _sym(kmm - ksm.T @ x)


def condensed_stiffness(assembled: Assembled, depths_m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Condensed lateral stiffness (N/m) at the stabiliser nodes (they must be mesh nodes).

    See the module docstring; ``assembled`` is :func:`drillwhirl.beam.assemble` at the hook
    load, with ``extra_nodes_m`` containing ``depths_m``.
    """
    nodes = [assembled.mesh.node_at(z, "stabilisers.depths_m") for z in depths_m]
    rows = assembled.translation_rows(nodes)
    if np.any(rows < 0):  # pragma: no cover - depths are strictly inside the string
        raise InputError("stabilisers.depths_m", list(depths_m), "depths of laterally free nodes")
    return static_condensation(assembled.K, rows)


def mean_axial_force(string: DrillString, hook_load: float, a: NDArray[np.float64],
                     b: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""Mean axial force :math:`\frac{1}{b-a}\int_a^b (H - W(z))\,\mathrm{d}z` (N) per span.

    :math:`W(z)` is piecewise linear, so the integral is exact:
    :math:`\int_a^b W = \sum_k w_k \int_a^b (z - z_k)_{[0, L_k]}\,\mathrm{d}z`.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    tops = np.asarray(string.section_tops_m)
    lens = np.array([s.length_m for s in string.sections])
    w = weight_per_length(string)

    def big_w_integral(z):  # ∫_0^z W(s) ds
        z = np.asarray(z, dtype=float)[..., None]
        inside = np.clip(z - tops, 0.0, lens)            # metres of section k above z
        # ∫_0^z (metres of section k above s) ds: ramps up inside, then linear
        below = np.clip(z - tops - lens, 0.0, None)
        return np.sum(w * (0.5 * inside**2 + lens * below), axis=-1)

    length = b - a
    return float(hook_load) - (big_w_integral(b) - big_w_integral(a)) / length


def nearest_neighbour_stiffness(string: DrillString, hook_load: float,
                                depths_m: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict]:
    r"""The paper's chain (Eq. 19): :math:`\bar f_j / l_j` per span (N/m).

    Returns
    -------
    K : ndarray (N, N)
        Chain matrix ``chain_stiffness(ground, coupling)``.
    info : dict
        ``span_edges_m`` (N + 2,), ``span_mean_force_n`` (N + 1,), ``span_stiffness_n_per_m``
        (N + 1,), ``ground_n_per_m`` (N,), ``coupling_n_per_m`` (N - 1,).
    """
    z = np.asarray(depths_m, dtype=float)
    pts = np.concatenate([[0.0], z, [string.length_m]])
    a, b = pts[:-1], pts[1:]
    fbar = mean_axial_force(string, hook_load, a, b)
    k = fbar / (b - a)
    n = z.size
    ground = np.zeros(n)
    if string.top != "free":
        ground[0] += k[0]
    if string.bottom != "free":
        ground[-1] += k[-1]
    coupling = k[1:-1]
    info = {"span_edges_m": pts, "span_mean_force_n": fbar, "span_stiffness_n_per_m": k,
            "ground_n_per_m": ground, "coupling_n_per_m": coupling}
    return chain_stiffness(ground, coupling), info
