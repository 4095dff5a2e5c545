"""Sensitivity of the five-stabiliser §3.1 sweep to the chosen eccentric mass and wall law.

Table 3 gives neither the eccentric mass m nor the wall stiffness k_s of the string; this
script runs the preset ``paper-drillstring`` (mode 1, 2.1 MN, 0.005 → 0.04 Hz, 500 s
steps) over a grid of m and k_s (the wall dashpot scaled as c_s ∝ √k_s so the restitution
stays the same), plus single changes of V_0, the time step, the integrator and the hook
load, and prints one Markdown row per run:

* first contact: stabiliser, speed; the contact order;
* the speed from which every stabiliser is in sustained contact (contact fraction >= 0.9);
* the regime at the last step: per stabiliser contact fraction and whirl_hz / spin
  (−R/δ = −11.43 is rolling backward whirl without slip, +1 forward synchronous whirl);
* the largest wall penetration / clearance;
* the linear (contact-free) steady mode-1 amplitude at the antinode at 0.025 Hz / δ,
  :math:`A = \\Omega^2 \\sum_i m_i e_i / (\\sum_i |M_i\\phi_i|\\,|\\omega_1^2 - \\Omega^2|)`.

    python benchmarks/string_sensitivity.py [--quick]
"""
from __future__ import annotations

import argparse
import math
import time
import warnings
from dataclasses import replace

import numpy as np


def linear_amplitude(chain, speed_hz: float) -> float:
    """Contact-free steady amplitude (m) of the tuned mode-1 response at its antinode."""
    from drillwhirl.model.modes import lateral_modes

    modes = lateral_modes(chain)
    phi = modes.shapes[:, 0]
    w1 = 2 * math.pi * modes.frequency_hz[0]
    om = 2 * math.pi * speed_hz
    mt = chain.lateral_mass
    return abs(float(om**2 * np.sum(chain.unbalance) / (np.sum(np.abs(mt * phi)) * (w1**2 - om**2))))


def run(case, label: str, run_over: dict | None = None, hook: float | None = None) -> dict:
    from drillwhirl.study import case_chain, run_case_sweep

    chain, _ = case_chain(case, hook_load_n=hook)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        ds = run_case_sweep(case, run_over=run_over or {}, hook_load_n=hook, progress=False)
        wall = time.perf_counter() - t0
    order = ds.contact_order.values
    first = [i for i in np.argsort(np.where(order > 0, order, 99), kind="stable") if order[i] > 0]
    cf = ds.contact_fraction.values
    sus = np.flatnonzero(np.all(cf >= 0.9, axis=1))
    spin = ds.spin_mean_hz.values[-1]
    ratio = ds.whirl_hz.values[-1] / spin
    return {
        "label": label,
        "first": f"{first[0] + 1} @ {ds.contact_onset_speed_hz.values[first[0]]:.3g} Hz" if first else "none",
        "order": ">".join(str(i + 1) for i in first) if first else "-",
        "all_sustained_hz": f"{ds.speed_hz.values[sus[0]]:.3g}" if sus.size else "-",
        "cf_last": " ".join(f"{c:.2f}" for c in cf[-1]),
        "whirl_over_spin_last": " ".join(f"{r:+.2f}" for r in ratio),
        "pen": float(ds.max_penetration_over_clearance.values.max()),
        "lin": linear_amplitude(chain, 0.025) / float(np.max(chain.clearance)),
        "wall_s": wall,
    }


def with_contact(case, **over):
    return replace(case, contact=replace(case.contact, **over))


def with_ecc(case, m: float):
    st = dict(case.stabilisers)
    st["eccentric_mass_kg"] = float(m)
    return replace(case, stabilisers=st)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="only the eccentric-mass column at k_s = 1e8")
    args = ap.parse_args()
    from drillwhirl.case import load_case

    base = load_case("paper-drillstring")
    ks0, cs0 = base.contact.stiffness, base.contact.damping
    rows = []
    masses = (200.0, 400.0, 700.0, 1000.0, 1500.0, 2500.0)
    stiff = (1e8,) if args.quick else (1e7, 1e8, 1e9)
    for ks in stiff:
        for m in masses:
            c = with_ecc(with_contact(base, stiffness=ks, damping=cs0 * math.sqrt(ks / ks0)), m)
            rows.append(run(c, f"m = {m:g} kg, k_s = {ks:g} N/m"))
    if not args.quick:
        rows.append(run(with_contact(base, slip_velocity=1e-4), "preset, V_0 = 1e-4 m/s"))
        rows.append(run(with_contact(base, slip_velocity=1e-2), "preset, V_0 = 1e-2 m/s"))
        rows.append(run(with_contact(base, damping=cs0 / 10), "preset, c_s / 10"))
        rows.append(run(with_contact(base, friction=0.1), "preset, mu_d = 0.1"))
        rows.append(run(base, "preset, dt / 2", {"dt_s": 0.5 * 0.012684356399628107}))
        rows.append(run(base, "preset, dopri5 rtol 1e-6", {"method": "dopri5", "rtol": 1e-6}))
        rows.append(run(base, "preset, rodas5 rtol 1e-6", {"method": "rodas5", "rtol": 1e-6}))
        for h in (2.08e6, 2.15e6):
            rows.append(run(base, f"preset, hook load {h / 1e6:g} MN", hook=h))
    print("| run | A_lin(0.025 Hz)/δ | first contact | order | all sustained from (Hz) | contact fraction at "
          "0.04 Hz | whirl/spin at 0.04 Hz | max penetration/δ | wall (s) |")
    print("|---|---:|---|---|---:|---|---|---:|---:|")
    for r in rows:
        print(f"| {r['label']} | {r['lin']:.2f} | {r['first']} | {r['order']} | {r['all_sustained_hz']} | "
              f"{r['cf_last']} | {r['whirl_over_spin_last']} | {r['pen']:.4f} | {r['wall_s']:.1f} |")


if __name__ == "__main__":
    main()
