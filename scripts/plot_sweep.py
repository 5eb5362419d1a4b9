"""Plot a sweep table: v_a/v0 and v_cm/v0 against t/D (the seed's Fig. 5) and the
projectile's largest-fragment fraction against t/D, one curve per other swept value.

Usage: plot_sweep.py OUT/table.csv   → OUT/va_vs_td.png, OUT/fragmentation_vs_td.png
(needs matplotlib: python3 -m venv target/plotenv && target/plotenv/bin/pip install matplotlib)
"""

import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

path = Path(sys.argv[1])
rows = list(csv.DictReader(path.open()))
keys = ["diameter", "v0", "epsilon", "kappa", "r_cut"]
varying = [k for k in keys if len({r[k] for r in rows}) > 1]
groups = defaultdict(list)
for r in rows:
    groups[tuple(f"{k} = {float(r[k]):g}" for k in varying)].append(r)

for name, ys, ylabel in [
    ("va_vs_td.png", ["v_a_over_v0", "v_cm_over_v0"], "speed / v0"),
    ("fragmentation_vs_td.png", ["projectile_largest_fraction"], "largest projectile fragment / its mass"),
]:
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for g, rs in groups.items():
        rs = sorted(rs, key=lambda r: float(r["t_over_d"]))
        for y, style in zip(ys, ["o-", "s:"]):
            ax.plot([float(r["t_over_d"]) for r in rs], [float(r[y]) for r in rs], style,
                    label=f"{y} " + ", ".join(g))
    if name.startswith("va"):
        td = sorted({float(r["t_over_d"]) for r in rows})
        ax.plot(td, [1 / (1 + 1.5 * t) for t in td], "k--", label="plug 1/(1 + 1.5 t/D)")
    ax.set_xlabel("t/D")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path.parent / name, dpi=120)
    print("wrote", path.parent / name)
