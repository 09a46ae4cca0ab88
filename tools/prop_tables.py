"""Generate the thrust and fuel-flow tables of a piston-propeller engine for a profile.

The light-aircraft sources we have (NASA CR-96008 for the Navion, Roskam for the Cessna 310) give
stability derivatives but no propulsion data beyond the engine's rated power, so the profiles'
engine tables are *derived* here from a simple, stated model and printed as TOML:

* available shaft power lapses with density by the Gagg and Farrar relation (Gagg & Farrar,
  "Altitude performance of aircraft engines equipped with gear-driven superchargers", SAE
  Transactions, 1934), as quoted in Gudmundsson, *General Aviation Aircraft Design*, 2014, ch. 7:
  ``P(h) = P_SL * (sigma - (1 - sigma) / 7.55)``;
* thrust is ``min(T_static, eta * P / V)`` with a constant propeller efficiency ``eta`` and a static
  thrust of ``k_static`` lbf per horsepower, both proportional to the power setting;
* fuel flow is ``BSFC * P``.

Usage: ``python tools/prop_tables.py HP ETA STATIC_LBF_PER_HP BSFC_LB_PER_HP_H``.
"""

from __future__ import annotations

import sys

from sim_core.environment.atmosphere import air
from sim_core.units import M_PER_FT, N_PER_LBF, RHO_SL, W_PER_HP

ALT_FT = [0.0, 5000.0, 10000.0, 15000.0, 20000.0, 25000.0]
MACH = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5]


def power_w(hp: float, alt_ft: float) -> float:
    sigma = air(alt_ft * M_PER_FT).rho_kgpm3 / RHO_SL
    return hp * W_PER_HP * (sigma - (1.0 - sigma) / 7.55)


def main() -> None:
    hp, eta, k_static, bsfc = (float(a) for a in sys.argv[1:5])
    print("[engines.thrust]")
    print('inputs = ["power_pct", "alt_ft", "mach"]')
    print("power_pct = [0.0, 100.0]")
    print(f"alt_ft = {ALT_FT}")
    print(f"mach = {MACH}")
    rows = []
    for alt in ALT_FT:
        a = air(alt * M_PER_FT).speed_of_sound_mps
        p = power_w(hp, alt)
        static_lbf = k_static * hp * p / (hp * W_PER_HP)
        row = []
        for m in MACH:
            v = m * a
            t = static_lbf if v <= 0.0 else min(static_lbf, eta * p / v / N_PER_LBF)
            row.append(round(t, 1))
        rows.append(row)
    zero = [[0.0] * len(MACH) for _ in ALT_FT]
    print("data_lbf = [")
    print("  [" + ", ".join(str(r) for r in zero) + "],")
    print("  [")
    for r in rows:
        print(f"    {r},")
    print("  ],")
    print("]")
    print("[engines.fuel_flow]")
    print('inputs = ["power_pct", "alt_ft"]')
    print("power_pct = [0.0, 100.0]")
    print(f"alt_ft = {ALT_FT}")
    ff = [round(bsfc * power_w(hp, alt) / W_PER_HP, 2) for alt in ALT_FT]
    print(f"data_lbph = [{[0.0] * len(ALT_FT)}, {ff}]")


if __name__ == "__main__":
    main()
