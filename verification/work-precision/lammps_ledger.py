"""The energy ledger of a LAMMPS run, broken-bond energy included.

LAMMPS tallies no energy for broken bonds, so its `etotal` drops by φ_b(r) at every
break. This drives the deck step by step through the LAMMPS Python module; after each
step with breaks (`f_BRK[1]` > 0) it finds the bonds that vanished and books
φ_b(r) = ½κ(r − r_eq)² at their current length — the length the break check saw, as
the check runs after the drift — exactly as hvi-dem's ledger does. Prints one JSON line:
the largest |E − E₀|/|E₀| over the steps that are multiples of `thermo_every`.

Usage (with the LAMMPS venv's python): lammps_ledger.py DECK_DIR THERMO_EVERY
"""

import json
import math
import os
import sys

from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, lammps


def main():
    deck_dir, thermo_every = sys.argv[1], int(sys.argv[2])
    os.chdir(deck_dir)
    lines = [l.strip() for l in open("in.lammps") if l.strip() and not l.startswith("#")]
    steps = int([l for l in lines if l.startswith("run ")][-1].split()[1])
    coeff = [l for l in lines if l.startswith("bond_coeff")][0].split()
    r_eq = float(coeff[2])
    kappa = float(coeff[3].split("*")[1])  # 0.5*K*step(r)*r^2
    lmp = lammps(cmdargs=["-screen", "none", "-log", "none"])
    for l in lines:
        if not (l.startswith("run ") or l.startswith("dump")):
            lmp.command(l)

    def bond_set():
        n, flat = lmp.gather_bonds()
        return {(min(flat[3 * k + 1], flat[3 * k + 2]), max(flat[3 * k + 1], flat[3 * k + 2])) for k in range(n)}

    lmp.command("run 0")
    e0 = lmp.get_thermo("etotal")
    bonds = bond_set()
    broken = 0.0
    worst = 0.0
    for step in range(1, steps + 1):
        lmp.command("run 1 pre no post no")
        if lmp.extract_fix("BRK", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 0) > 0:
            now = bond_set()
            x = lmp.gather_atoms("x", 1, 3)
            for i, j in bonds - now:
                r = math.dist(x[3 * (i - 1):3 * i], x[3 * (j - 1):3 * j])
                broken += 0.5 * kappa * (r - r_eq) ** 2 if r > r_eq else 0.0
            bonds = now
        if step % thermo_every == 0 or step == steps:
            e = lmp.get_thermo("etotal") + broken
            worst = max(worst, abs(e - e0) / abs(e0))
    print(json.dumps({"max_rel_ledger_error": worst, "broken_energy": broken, "breaks": int(lmp.extract_fix("BRK", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 1))}))


if __name__ == "__main__":
    main()
