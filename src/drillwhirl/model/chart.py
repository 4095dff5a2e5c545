"""The contact frame: polar coordinates of the discs the wall pushes, for ``rk4w``.

In sustained contact the stiff part of the chain is radial: the wall spring and dashpot
k_s(ρ − δ) + c_s ρ̇ act along the outward normal n̂ = (cos φ, sin φ), and the friction
damper μ_d F_n/V_0 acts on the slip V_rel = R·Ω + v_t.  Both directions turn with the
whirl (0.3 rad in 10 ms at 4.8 Hz), so a linearisation in the fixed x, y frame at the
start of a step misses them by the end of it; in the polar coordinates of the disc centre
they are fixed, and a linearly implicit step with the Jacobian of only these terms is
stable at steps set by the smooth dynamics instead of the 49 Hz wall mode.

**Chart.**  For a disc whose contact mode is frozen to pushing, the slots of x, y, ẋ, ẏ
hold instead

    ρ = |r|,  φ = atan2(y, x),  v_r = n̂·v,  v_t = t̂·v    (t̂ = (−sin φ, cos φ)),

with the rates (a = the Cartesian acceleration of :func:`~drillwhirl.model.dynamics.rhs`)

    ρ̇ = v_r,  φ̇ = v_t/ρ,  v̇_r = n̂·a + v_t²/ρ,  v̇_t = t̂·a − v_r v_t/ρ .

Every other slot (θ, θ̇, the free discs, the work integrals) is unchanged.  :func:`chart`
maps a state and its rate into the chart and a state back;
:func:`~drillwhirl.model.dynamics.chart_rhs` gives the rates in it.

**W operator.**  :func:`chart_wprep` builds, per pushing disc, the Jacobian of the rates
of (ρ, φ, θ, v_r, v_t, θ̇) with respect to the same six, from

* the kinematics (ρ̇ = v_r, φ̇ = v_t/ρ, θ̇) and the centripetal and Coriolis terms;
* the wall force F_n = k_s(ρ − δ) + c_s v_r and the friction F_t = −μ_d F_n tanh(s),
  s = (R·Ω + v_t)/V_0, mapped to (v̇_r, v̇_t, θ̈) through the disc's inverse inertia block
  (which couples them through the unbalance m e: without it the wall force's torque on
  the eccentric mass, 40 % of k_s/M̃ for Table 1, is missed and the step is unstable);

and factorises I − hγ J.  Everything else (lateral and torsional springs, the unbalance
forcing, the coupling between discs) is left to the explicit part of the W-method: its
order holds for any W (Rang & Angermann 2005).
"""
from __future__ import annotations

import math

from .._jit import njit

from ..contact.laws import friction_force, friction_slope, pushing_normal_force
from .layout import state_offsets

W_FORCING = 2.0     # rk4w: radians of the unbalance forcing, seen in the contact frame, per step at most
W_FREE = 1.5        # rk4w: h × the fastest free (torsional or lateral) angular frequency at most
W_RINGING = 0.5     # rk4w: wall-mode ringing amplitude at most this fraction of the penetration
W_FREE_SLIDING = 0.5  # rk4w: W_FREE while a pushing disc slides (|slip| > W_SLIDING_SLIP V_0: friction saturated)
W_SLIDING_SLIP = 3.0
LU_TINY = 1e-12     # a pivot below this (the operator is ~I + O(h²k_s/M̃)) refuses the step


@njit(cache=True, inline="always")
def contact_frame_to_cartesian(v, args, u):
    """The x, y frame state ``u`` of the contact-frame state ``v`` (every slot copied,
    the pushing discs' x, y, ẋ, ẏ rebuilt from ρ, φ, v_r, v_t)."""
    n = args.table.size
    o = state_offsets(n)
    mode = args.contact_mode
    for k in range(v.size):
        u[k] = v[k]
    for i in range(n):
        if mode[i] > 0.0:
            rho = v[o.x + i]
            c = math.cos(v[o.y + i])
            s = math.sin(v[o.y + i])
            vr = v[o.vx + i]
            vt = v[o.vy + i]
            u[o.x + i] = rho * c
            u[o.y + i] = rho * s
            u[o.vx + i] = vr * c - vt * s
            u[o.vy + i] = vr * s + vt * c


@njit(cache=True, inline="always")
def contact_frame_rates(v, u, args, du):
    """Turn ``du`` = f(u) (x, y frame) into the contact-frame rates of ``v`` in place
    (the pushing discs' four slots; ``u`` = the x, y state of ``v``)."""
    n = args.table.size
    o = state_offsets(n)
    mode = args.contact_mode
    for i in range(n):
        if mode[i] > 0.0:
            rho = v[o.x + i]
            vr = v[o.vx + i]
            vt = v[o.vy + i]
            c = u[o.x + i] / rho
            s = u[o.y + i] / rho
            ax = du[o.vx + i]
            ay = du[o.vy + i]
            du[o.x + i] = vr
            du[o.y + i] = vt / rho
            du[o.vx + i] = c * ax + s * ay + vt * vt / rho
            du[o.vy + i] = -s * ax + c * ay - vr * vt / rho


@njit(cache=True, inline="always")
def chart(t, u, f, args, v, fv, direction):
    """Change of coordinates of the kernel contract (``rk4w``).

    ``direction`` > 0: (u, f) in the x, y frame → (v, fv) in the contact frame (whose
    rates :func:`~drillwhirl.model.dynamics.chart_rhs` gives).  ``direction`` ≤ 0: the
    contact-frame ``u`` → the x, y frame ``v`` (``f``, ``fv`` unused)."""
    n = args.table.size
    o = state_offsets(n)
    mode = args.contact_mode
    if direction <= 0:
        contact_frame_to_cartesian(u, args, v)
        return
    for k in range(u.size):
        v[k] = u[k]
        fv[k] = f[k]
    for i in range(n):
        if mode[i] > 0.0:
            x = u[o.x + i]
            y = u[o.y + i]
            rho = math.sqrt(x * x + y * y)
            c = x / rho
            s = y / rho
            v[o.x + i] = rho
            v[o.y + i] = math.atan2(y, x)
            args.chart_lu[n + i, 2, 0] = c          # n̂ at the step start, for chart_wprep
            args.chart_lu[n + i, 2, 1] = s
            v[o.vx + i] = c * u[o.vx + i] + s * u[o.vy + i]
            v[o.vy + i] = -s * u[o.vx + i] + c * u[o.vy + i]
    contact_frame_rates(v, u, args, fv)


@njit(cache=True, inline="always")
def _unit_response(b1, b2, b3, sa, ca, ub, im, ij, nx, ny):
    """(n̂·a, t̂·a, θ̈) of a unit generalised force (b1, b2, b3) through the disc's 3×3
    inertia block (the closed form of :func:`~drillwhirl.model.dynamics.rhs`)."""
    thdd = (b3 + ub * (sa * b1 - ca * b2) * im) * ij
    ax = (b1 + ub * sa * thdd) * im
    ay = (b2 - ub * ca * thdd) * im
    return nx * ax + ny * ay, -ny * ax + nx * ay, thdd


@njit(cache=True, inline="always")
def _force_rows(lu, i, row, per_fn, per_ft, ks, cs, cf, R):
    """Row ``row`` of disc i's J (``lu[i]``) from F_n = k_s(ρ−δ) + c_s v_r and F_t's
    slope −c_f in v_t + R θ̇."""
    lu[i, row, 0] += per_fn * ks
    lu[i, row, 3] += per_fn * cs
    lu[i, row, 4] -= per_ft * cf
    lu[i, row, 5] -= per_ft * cf * R


@njit(cache=True, inline="always")
def chart_wprep(t, v, f, hg, args, work, dfdt):
    """Factorise, per pushing disc, I − hg J of the contact-frame rates (see the module
    docstring) into ``args.chart_lu``; ∂f/∂t is taken as 0 (allowed for a W-method).
    Called at the step start right after :func:`chart`, whose n̂ it reuses (cos and sin of
    φ to round-off: any W keeps the W-method's order).
    Returns False if a pivot is below :data:`LU_TINY`.

    ``chart_lu`` is indexed in place, never through views of it: a view made inside a
    loop costs reference-count operations that Numba cannot prune from the W step
    around it (measured: ~0.5 µs per step)."""
    tab = args.table
    drive = args.drive
    mode = args.contact_mode
    lu = args.chart_lu
    n = tab.size
    o = state_offsets(n)
    tau = t - drive[0].t0
    psi = drive[0].psi0 + drive[0].omega0 * tau + 0.5 * drive[0].alpha * tau * tau
    psid = drive[0].omega0 + drive[0].alpha * tau
    for k in range(dfdt.size):
        dfdt[k] = 0.0
    ok = True
    for i in range(n):
        if mode[i] <= 0.0:
            continue
        for a in range(6):
            for b in range(6):
                lu[i, a, b] = 0.0
        rho = v[o.x + i]
        vr = v[o.vx + i]
        vt = v[o.vy + i]
        ks = tab[i].contact_stiffness
        cs = tab[i].contact_damping
        R = tab[i].radius
        # kinematics, centripetal and Coriolis terms; rows/columns 0 ρ, 1 φ, 2 θ, 3 v_r, 4 v_t, 5 θ̇
        lu[i, 0, 3] = 1.0
        lu[i, 1, 0] = -vt / (rho * rho)
        lu[i, 1, 4] = 1.0 / rho
        lu[i, 2, 5] = 1.0
        lu[i, 3, 0] = -vt * vt / (rho * rho)
        lu[i, 3, 4] = 2.0 * vt / rho
        lu[i, 4, 0] = vr * vt / (rho * rho)
        lu[i, 4, 3] = -vt / rho
        lu[i, 4, 4] = -vr / rho
        # the wall and friction forces through the inertia block
        fn = pushing_normal_force(rho - tab[i].clearance, vr, ks, cs)
        slip = ((psid + v[o.theta_rate + i]) * R + vt) / tab[i].slip_velocity
        dft_dfn = friction_force(slip, 1.0, tab[i].friction)               # ∂F_t/∂F_n
        cf = friction_slope(slip, fn, tab[i].friction, tab[i].slip_velocity)  # −∂F_t/∂V_rel
        nx = lu[n + i, 2, 0]         # n̂ = (cos φ, sin φ), kept by chart() at the step start
        ny = lu[n + i, 2, 1]
        a = psi + v[o.theta + i] + tab[i].phase
        sa = math.sin(a)
        ca = math.cos(a)
        ub = tab[i].unbalance
        im = tab[i].inv_lateral_mass
        ij = tab[i].inv_effective_inertia
        gn0, gn1, gn2 = _unit_response(-nx, -ny, 0.0, sa, ca, ub, im, ij, nx, ny)   # F_n pushes along −n̂
        gt0, gt1, gt2 = _unit_response(-ny, nx, R, sa, ca, ub, im, ij, nx, ny)      # F_t along t̂, torque R F_t
        _force_rows(lu, i, 3, gn0 + gt0 * dft_dfn, gt0, ks, cs, cf, R)    # rows v̇_r, v̇_t, θ̈: per newton
        _force_rows(lu, i, 4, gn1 + gt1 * dft_dfn, gt1, ks, cs, cf, R)    # of F_n (the friction follows
        _force_rows(lu, i, 5, gn2 + gt2 * dft_dfn, gt2, ks, cs, cf, R)    # it) and of F_t
        for a in range(6):
            for b in range(6):
                lu[i, a, b] = -hg * lu[i, a, b]
            lu[i, a, a] += 1.0
        for k in range(6):                   # LU without pivoting: the operator is I + O(hg)
            if not (abs(lu[i, k, k]) > LU_TINY):
                ok = False
            inv = 1.0 / lu[i, k, k]
            for r in range(k + 1, 6):
                lu[i, r, k] *= inv
                fk = lu[i, r, k]
                if fk != 0.0:
                    for c2 in range(k + 1, 6):
                        lu[i, r, c2] -= fk * lu[i, k, c2]
    return ok


@njit(cache=True, inline="always")
def chart_wsolve(work, r, out, args):
    """Apply (I − hg J)⁻¹ of :func:`chart_wprep`: the pushing discs' six slots through
    their LU factors (``chart_lu[n + i, 1]`` holds the right-hand side, solved in place),
    every other slot unchanged (its row of J is zero)."""
    mode = args.contact_mode
    lu = args.chart_lu
    n = args.table.size
    o = state_offsets(n)
    for k in range(r.size):
        out[k] = r[k]
    for i in range(n):
        if mode[i] > 0.0:
            b = n + i
            lu[b, 1, 0] = r[o.x + i]
            lu[b, 1, 1] = r[o.y + i]
            lu[b, 1, 2] = r[o.theta + i]
            lu[b, 1, 3] = r[o.vx + i]
            lu[b, 1, 4] = r[o.vy + i]
            lu[b, 1, 5] = r[o.theta_rate + i]
            for k in range(6):
                for q in range(k + 1, 6):
                    lu[b, 1, q] -= lu[i, q, k] * lu[b, 1, k]
            for k in range(5, -1, -1):
                s = lu[b, 1, k]
                for c2 in range(k + 1, 6):
                    s -= lu[i, k, c2] * lu[b, 1, c2]
                lu[b, 1, k] = s / lu[i, k, k]
            out[o.x + i] = lu[b, 1, 0]
            out[o.y + i] = lu[b, 1, 1]
            out[o.theta + i] = lu[b, 1, 2]
            out[o.vx + i] = lu[b, 1, 3]
            out[o.vy + i] = lu[b, 1, 4]
            out[o.theta_rate + i] = lu[b, 1, 5]


@njit(cache=True, inline="always")
def chart_step(t, u, f, args):
    """The largest contact-frame W step [s] from (t, u), f = f(t, u) (``rk4w``), 0 where
    none is taken.

    * 0 within ``args.steps.memory`` of the last located crossing (impacts, bouncing,
      releases, a speed step's start: RK4 at the base step there, as ``rk4``), whenever
      a disc with a wall is not pushing (free flight and mixed states: ``rk4r``'s rules),
      and while a pushing disc rings on the wall: the W step is L-stable and damps the
      wall mode within a step, which is right only where that mode is quasi-static.  The
      ringing amplitude A = √((v̇_r/ω_c²)² + (v_r/ω_c)²) (v̇_r/ω_c² is the distance to the
      quasi-static radius) must be ≤ W_RINGING × the penetration ρ − δ, so that the
      ringing cannot take the disc off the wall (which the frozen pushing mode would
      hide inside a long step);
    * else the smallest over the discs of W_FORCING / |Ω − φ̇| (the unbalance forcing as
      the contact frame sees it: Ω the spin, φ̇ the whirl; the inertia coupling of the
      wall force through m e turns at that rate, and the W operator is frozen over the
      step) and W_FREE / ω_free, ω_free the fastest free lateral or torsional mode
      (explicit in the W step), W_FREE_SLIDING / ω_free while a pushing disc slides
      (|V_rel| > 3 V_0: the friction damper, which steadies the rolling orbit, is then
      gone; measured: full annular forward rub, 20× the unbalance at 0.3 Hz and
      μ_d = 0.05, turns into bouncing at h ω_free = 0.87 and is rk4's at 0.5).
    """
    rule = args.steps
    tab = args.table
    drive = args.drive
    mode = args.contact_mode
    n = tab.size
    o = state_offsets(n)
    psid = drive[0].omega0 + drive[0].alpha * (t - drive[0].t0)
    lim = W_FREE / rule[0].free_rate if rule[0].free_rate > 0.0 else 1e300
    if t - rule[0].last_event < rule[0].memory:
        lim = 0.0
    pushing = 0
    for i in range(n):
        if tab[i].contact_on > 0.0:
            if mode[i] > 0.0:
                pushing += 1
                x = u[o.x + i]
                y = u[o.y + i]
                r2 = x * x + y * y
                rho = math.sqrt(r2)
                c = x / rho
                s = y / rho
                vr = c * u[o.vx + i] + s * u[o.vy + i]
                vt = -s * u[o.vx + i] + c * u[o.vy + i]
                ar = c * f[o.vx + i] + s * f[o.vy + i] + vt * vt / rho         # v̇_r
                wc = tab[i].wall_rate
                ring = (ar / (wc * wc)) ** 2 + (vr / wc) ** 2
                if ring > (W_RINGING * (rho - tab[i].clearance)) ** 2:
                    lim = 0.0
                rel = abs(psid + u[o.theta_rate + i] - vt / rho)
                if rel > 0.0:
                    lim = min(lim, W_FORCING / rel)
                slip = (psid + u[o.theta_rate + i]) * tab[i].radius + vt
                if abs(slip) > W_SLIDING_SLIP * tab[i].slip_velocity and rule[0].free_rate > 0.0:
                    lim = min(lim, W_FREE_SLIDING / rule[0].free_rate)
            else:
                lim = 0.0
    return lim if pushing > 0 else 0.0
