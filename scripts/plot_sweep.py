"""Plot a sweep's ensemble table with error bars (± one standard error of the mean over
the seeds; N is in the legend): by default v_a/v0 and v_cm/v0 against t/D
(Watson & Steinhauser 2017, Fig. 5) beside the plug estimate, and the projectile's largest-fragment fraction against
t/D, one curve per other swept value.

Usage: plot_sweep.py OUT/ensemble.csv [--x COLUMN] [--y OBS[,OBS…]] [--name FILE.png]
  default → OUT/va_vs_td.png and OUT/fragmentation_vs_td.png; with --y one figure named
  --name (default OUT/OBS_vs_COLUMN.png). COLUMN is a settings column of the table
  (t_over_d, diameter, travel_d, kappa, r_cut, …); OBS an observable name.
(needs matplotlib: python3 -m venv target/plotenv && target/plotenv/bin/pip install matplotlib)
"""

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SETTINGS = ["t_over_d", "diameter", "v0", "epsilon", "kappa", "r_cut", "travel_d"]


def groups(rows, x):
    varying = [k for k in SETTINGS if k != x and len({r[k] for r in rows}) > 1]
    g = defaultdict(list)
    for r in rows:
        g[tuple(f"{k} = {float(r[k]):.4g}" for k in varying)].append(r)
    return g


def figure(rows, x, ys, path, ylabel, plug=False):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for g, rs in groups(rows, x).items():
        rs = sorted(rs, key=lambda r: float(r[x]))
        for y, m in zip(ys, ["o-", "s:", "^-.", "v--"]):
            n = sorted({int(r[f"{y}_n"]) for r in rs})
            ax.errorbar([float(r[x]) for r in rs], [float(r[f"{y}_mean"]) for r in rs],
                        yerr=[float(r[f"{y}_se"]) if r[f"{y}_se"] not in ("NaN", "nan") else 0 for r in rs],
                        fmt=m, capsize=3, ms=4,
                        label=f"{y} " + ", ".join(g) + f" (N = {'–'.join(map(str, n))})")
    if plug:
        td = sorted({float(r["t_over_d"]) for r in rows})
        ax.plot(td, [1 / (1 + 1.5 * t) for t in td], "k--", label="plug 1/(1 + 1.5 t/D)")
    ax.set_xlabel(x)
    ax.set_ylabel(ylabel + " (mean ± standard error)")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("wrote", path)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("table")
    p.add_argument("--x", default="t_over_d")
    p.add_argument("--y")
    p.add_argument("--name")
    a = p.parse_args()
    path = Path(a.table)
    rows = list(csv.DictReader(path.open()))
    if a.y:
        ys = a.y.split(",")
        out = Path(a.name) if a.name else path.parent / f"{ys[0]}_vs_{a.x}.png"
        figure(rows, a.x, ys, out, ", ".join(ys))
        return
    figure(rows, a.x, ["v_a_over_v0", "v_cm_over_v0"], path.parent / "va_vs_td.png",
           "speed / v0", plug=a.x == "t_over_d")
    figure(rows, a.x, ["projectile_largest_fraction"], path.parent / "fragmentation_vs_td.png",
           "largest projectile fragment / its mass")


if __name__ == "__main__":
    main()
