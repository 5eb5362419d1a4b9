"""Plot a run's cumulative fragment size distributions N(≥L) (projectile and cloud) on
log-log axes beside the NASA Standard Breakup Model slope −1.71.

Usage: plot_fragments.py RUN_DIR   → RUN_DIR/fragments.png
(needs matplotlib: python3 -m venv target/plotenv && target/plotenv/bin/pip install matplotlib)
"""

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

run = Path(sys.argv[1])
pts = {"projectile": [], "cloud": []}
for line in (run / "fragments.tsv").read_text().splitlines()[1:]:
    s, l, n = line.split("\t")
    pts[s].append((float(l), int(n)))
a = json.loads((run / "analysis.json").read_text())
fig, ax = plt.subplots(figsize=(5.5, 4))
for (name, p), m in zip(pts.items(), "os"):
    if p:
        ax.loglog([x[0] for x in p], [x[1] for x in p], m, ms=3, label=name)
c = pts["cloud"] or pts["projectile"]
if c:
    l0, n0 = c[-1]
    ls = [l0, 10 * l0]
    ax.loglog(ls, [n0 * (x / l0) ** -1.71 for x in ls], "k--", label="slope −1.71 (NASA SBM)")
ax.set_xlabel("fragment size L (σ, equal-volume sphere)")
ax.set_ylabel("N(≥ L)")
ax.set_title(f"t/D = {a['t_over_d']:.3f}, v0 = {a['impact']['v0']:.3f} σ/τ")
ax.legend(fontsize=8)
ax.grid(alpha=0.3, which="both")
fig.tight_layout()
fig.savefig(run / "fragments.png", dpi=120)
print("wrote", run / "fragments.png")
