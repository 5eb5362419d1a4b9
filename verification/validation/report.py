"""Validation report: reads the runs under OUT (written by run.sh) and writes figures and
README.md into REPORT_DIR.  Usage: report.py OUT REPORT_DIR"""

import csv
import json
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, rep = Path(sys.argv[1]), Path(sys.argv[2])
NASA_SLOPE = -1.71
COMPLETE = 0.10  # "fragments completely": largest projectile fragment < 10% of its mass
SURVIVES = 0.50  # "a large central fragment survives": largest fragment > 50%


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except ValueError:
                pass
    return rows


wall = dict(line.split() for line in (out / "wall.txt").read_text().splitlines())
fig5 = table(out / "fig5/table.csv")
thin = table(out / "thin/table.csv")
res = table(out / "resolution/table.csv")
cal = table(out / "calibrate/calibration.csv")
default = json.loads((out / "default/analysis.json").read_text())
default_summary = json.loads((out / "default/summary.json").read_text())
cuts = sorted({r["r_cut"] for r in fig5}, reverse=True)
by_cut = {c: sorted([r for r in fig5 if r["r_cut"] == c], key=lambda r: r["t_over_d"]) for c in cuts}

# --- Figures ---------------------------------------------------------------------------
fig, ax = plt.subplots(figsize=(6, 4.2))
for c, m, col in zip(cuts, "os^", ["C0", "C3", "C2"]):
    rows = by_cut[c]
    ax.plot([r["t_over_d"] for r in rows], [r["v_a_over_v0"] for r in rows], m + "-",
            color=col, label=f"v_a/v0, r_cut = {c:g} σ")
    ax.plot([r["t_over_d"] for r in rows], [r["v_cm_over_v0"] for r in rows], m + ":",
            color=col, mfc="none", label=f"v_cm/v0, r_cut = {c:g} σ")
td = [r["t_over_d"] for r in by_cut[cuts[0]]]
ax.plot(td, [1 / (1 + 1.5 * t) for t in td], "k--", label="plug: 1/(1 + 1.5 t/D)")
ax.set_xlabel("t/D")
ax.set_ylabel("speed / v0")
ax.set_title("Debris cloud at 6.7 km/s, D = 17 spacings")
ax.legend(fontsize=7)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(rep / "fig5_va.png", dpi=120)

fig, ax = plt.subplots(figsize=(6, 4.2))
for c, m in zip(cuts, "os^"):
    rows = by_cut[c]
    ax.plot([r["t_over_d"] for r in rows], [r["projectile_largest_fraction"] for r in rows],
            m + "-", label=f"largest projectile fragment, r_cut = {c:g} σ")
ax.axhline(COMPLETE, color="grey", ls=":", label="'complete' threshold")
ax.set_xlabel("t/D")
ax.set_ylabel("mass fraction of the projectile")
ax.set_ylim(0, 1.05)
ax.set_title("Projectile fragmentation at 6.7 km/s")
ax.legend(fontsize=7)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(rep / "fragmentation.png", dpi=120)

fig, ax = plt.subplots(figsize=(5.5, 4))
ax.plot([r["diameter"] for r in res], [r["v_a_over_v0"] for r in res], "o-", label="v_a/v0")
ax.plot([r["diameter"] for r in res], [r["v_cm_over_v0"] for r in res], "s-", label="v_cm/v0")
ax.plot([r["diameter"] for r in res], [r["ratio"] for r in res], "^-", label="R = L_a/L_r")
ax.set_xlabel("projectile diameter D (lattice spacings)")
ax.set_title("Resolution, t/D ≈ 0.41, 6.5 km/s")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(rep / "resolution.png", dpi=120)


def cumulative(path):
    pts = {"projectile": [], "cloud": []}
    for line in Path(path).read_text().splitlines()[1:]:
        s, l, n = line.split("\t")
        pts[s].append((float(l), int(n)))
    return pts


fig, ax = plt.subplots(figsize=(5.5, 4))
runs = [("default scene (r_cut 1.5), t/D 0.41, 6.5 km/s", out / "default/fragments.tsv")]
p041 = [r for r in by_cut[min(cuts)] if abs(r["t_over_d"] - 0.41) < 0.01][0]
runs.append((f"r_cut {min(cuts):g}, t/D 0.41, 6.7 km/s",
             out / "fig5/points" / p041["point"] / "fragments.tsv"))
for (label, p), m in zip(runs, "os"):
    c = cumulative(p)["cloud"]
    ax.loglog([x[0] for x in c], [x[1] for x in c], m, ms=3, label="cloud: " + label)
lref = [2.0, 10.0]
ax.loglog(lref, [200 * (x / 2.0) ** NASA_SLOPE for x in lref], "k--", label="slope −1.71 (NASA SBM)")
ax.set_xlabel("fragment size L (σ, equal-volume sphere)")
ax.set_ylabel("N(≥ L)")
ax.legend(fontsize=7)
ax.grid(alpha=0.3, which="both")
fig.tight_layout()
fig.savefig(rep / "fragments.png", dpi=120)

shutil.copy(out / "default/cloud.png", rep / "cloud_default.png")
p006 = [r for r in by_cut[min(cuts)] if abs(r["t_over_d"] - 0.06) < 0.01][0]
shutil.copy(out / "fig5/points" / p041["point"] / "cloud.png", rep / "cloud_calibrated_td0.41.png")
shutil.copy(out / "fig5/points" / p006["point"] / "cloud.png", rep / "cloud_calibrated_td0.06.png")

# --- Checks ----------------------------------------------------------------------------
def verdict(ok):
    return "**reproduced**" if ok else "**not reproduced**"


lines = []
w = lines.append
w("# Validation: does the model reproduce the seed's findings?\n")
w("Regenerate everything with `verification/validation/run.sh` (runs are kept under "
  "`target/validation/`, and a rerun resumes finished points). This file and the figures "
  "beside it are written by `report.py`.\n")
w("## Experimental numbers\n")
w("None. No measured debris-cloud velocity, length or fragment count is used anywhere in "
  "this report: every check below is a qualitative finding of the seed or a model-internal "
  "estimate (the momentum plug). The only physical constants are aluminium's density "
  "ρ = 2.70 g/cm³ and longitudinal sound speed c_L = 6.42 km/s (handbook values, e.g. "
  "Kaye & Laby, *Tables of Physical and Chemical Constants*), used to map reduced units "
  "to mm, µs and km/s. The NASA Standard Breakup Model slope −1.71 (Johnson et al., "
  "Adv. Space Res. 28(9), 2001) is an empirical fit to satellite breakups, shown for "
  "comparison only.\n")
w("## Set-up\n")
w("Default material ε = 1, κ = 100 ε/σ², `lammps` break rule, dt = 0.002 τ; projectile "
  "a sphere of D = 17 lattice spacings, plate a disc 51 spacings across, "
  "t/D = layers/17; each run lasts 3000 steps × (D/17)·(8.6 σ/τ / v0) of dt = 0.002 τ, in which "
  "the projectile's initial speed would carry it 51.6·(D/17) σ ≈ 2.7 D (it starts 2.2 σ "
  "from the plate). Cloud measures use the 99th "
  "percentile (src/analysis/cloud.rs): v_a = Q99 of axial speed, L_a = Q99 − Q1 of "
  "axial depth, L_r = 2·Q99 of distance from the axis, over the particles behind the "
  "plate's initial rear face that are not part of the perforated plate.\n")
cpu = {"fig5": fig5, "thin": thin, "resolution": res, "calibrate": cal}
w("Run times on this shared 2-core machine, two points at a time: the default scene "
  f"{default_summary['wall_seconds']:.0f} s; summed over each sweep's points (each point's own "
  "wall time, kept when a rerun resumes it): "
  + ", ".join(f"{k} {sum(r['wall_seconds'] for r in t):.0f} s ({len(t)} runs)" for k, t in cpu.items())
  + ". Last regeneration, elapsed: "
  + ", ".join(f"{k} {float(v):.0f} s" for k, v in wall.items()) + ".\n")

w("## 1. v_a/v0 falls as t/D rises (Fig. 5)\n")
w("![v_a/v0 against t/D](fig5_va.png)\n")
w("| t/D | " + " | ".join(f"v_a/v0 (r_cut {c:g})" for c in cuts)
  + " | " + " | ".join(f"v_cm/v0 (r_cut {c:g})" for c in cuts) + " | plug 1/(1+1.5t/D) | particles | wall s |")
w("|---" * (3 + 2 * len(cuts)) + "|---|")
for k, r0 in enumerate(by_cut[cuts[0]]):
    rs = [by_cut[c][k] for c in cuts]
    w(f"| {r0['t_over_d']:.3f} | " + " | ".join(f"{r['v_a_over_v0']:.3f}" for r in rs) + " | "
      + " | ".join(f"{r['v_cm_over_v0']:.3f}" for r in rs)
      + f" | {r0['plug_over_v0']:.3f} | {int(r0['particles'])} | "
      + "/".join(f"{r['wall_seconds']:.1f}" for r in rs) + " |")
for c in cuts:
    rows = by_cut[c]
    va = [r["v_a_over_v0"] for r in rows]
    falls = sum(b < a for a, b in zip(va, va[1:]))
    ok = va[-1] < va[0] and falls >= len(va) - 2
    w(f"\nr_cut = {c:g}: v_a/v0 goes from {va[0]:.3f} at t/D = {rows[0]['t_over_d']:.3f} to "
      f"{va[-1]:.3f} at t/D = {rows[-1]['t_over_d']:.3f}, falling in {falls} of "
      f"{len(va) - 1} steps — {verdict(ok)}.")
w("\nAt the thinnest plates v_a/v0 exceeds 1: the leading edge is plate material "
  "struck ahead of the projectile (a light particle hit by a heavy body leaves at up to "
  "twice its speed), as the side views show.\n")

w("## 2. At t/D ≈ 0.42 the impactor fragments completely\n")
w(f"Criterion: the largest projectile fragment holds less than {COMPLETE:.0%} of its mass.\n")
w("![fragmentation against t/D](fragmentation.png)\n")
for c in cuts:
    r = [r for r in by_cut[c] if abs(r["t_over_d"] - 0.41) < 0.01][0]
    ok = r["projectile_largest_fraction"] < COMPLETE
    w(f"- r_cut = {c:g}, t/D = {r['t_over_d']:.3f}: {int(r['projectile_fragments'])} projectile "
      f"fragments, largest {r['projectile_largest_fraction']:.3f} of its mass — {verdict(ok)}.")
w(f"- Default scene (r_cut 1.5, t/D 0.412, 6.5 km/s): largest fragment "
  f"{default['projectile']['largest_fraction']:.3f}, {default['projectile']['count']} fragments.")
r_eq = 2 ** (1 / 6)
w(f"\nWith the default r_cut = {cuts[0]:g} σ (bonds survive {(cuts[0] - r_eq) / r_eq:.0%} strain) "
  f"the projectile stays whole; at the calibrated r_cut = {min(cuts):g} σ "
  f"({(min(cuts) - r_eq) / r_eq:.0%} strain) it breaks up. The failure length, more than κ, "
  "controls this (see the calibration below).\n")
w(f"| default scene, t/D 0.41 | r_cut {min(cuts):g}, t/D 0.41, 6.7 km/s | r_cut {min(cuts):g}, t/D 0.06, 6.7 km/s |")
w("|---|---|---|")
w("| ![](cloud_default.png) | ![](cloud_calibrated_td0.41.png) | ![](cloud_calibrated_td0.06.png) |")
w("\nSide views (x across, impact axis down, projectile from the top; colour = log of "
  "the size of the particle's fragment, dark = single particles, yellow = largest; grey "
  "line = the plate's initial rear face).\n")

w("## 3. At t/D = 0.05 a large central fragment survives\n")
w(f"Criterion: the largest projectile fragment holds more than {SURVIVES:.0%} of its mass. "
  "D = 20 spacings, one plate layer (t/D = 0.05 exactly), 6.7 km/s.\n")
for r in thin:
    ok = r["projectile_largest_fraction"] > SURVIVES
    w(f"- r_cut = {r['r_cut']:g}: largest fragment {r['projectile_largest_fraction']:.3f} of the "
      f"projectile, {int(r['projectile_fragments'])} fragments, v_a/v0 = {r['v_a_over_v0']:.3f} "
      f"({int(r['particles'])} particles, {r['wall_seconds']:.1f} s) — {verdict(ok)}.")

w("\n## Fragment size distribution\n")
w("![cumulative fragment size distribution](fragments.png)\n")
w("Slope of log N(≥L) against log L for the cloud's fragments of ≥ 3 particles "
  "(NASA SBM: −1.71), 6.7 km/s, D = 17:\n")
w("| t/D | " + " | ".join(f"r_cut {c:g}" for c in cuts) + " |")
w("|---" * (1 + len(cuts)) + "|")
for k, r0 in enumerate(by_cut[cuts[0]]):
    w(f"| {r0['t_over_d']:.3f} | " + " | ".join(
        f"{by_cut[c][k]['cloud_slope']:.2f} ({int(by_cut[c][k]['cloud_fragments'])} fragments)"
        for c in cuts) + " |")
w("\nFragments span sizes of less than a decade (3 particles to a few hundred), so these "
  "slopes are rough.\n")

w("\n## 4. Cloud centre-of-mass speed against the momentum plug v0/(1 + 1.5 t/D)\n")
w("The plug estimate shares the projectile's momentum with the plate disc of diameter D it "
  "punches out. The table in §1 lists v_cm/v0 beside it; relative differences:\n")
for c in cuts:
    d = [(r["v_cm_over_v0"] - r["plug_over_v0"]) / r["plug_over_v0"] for r in by_cut[c]]
    w(f"- r_cut = {c:g}: from {min(d):+.1%} to {max(d):+.1%} over t/D "
      f"{by_cut[c][0]['t_over_d']:.2f}–{by_cut[c][-1]['t_over_d']:.2f}.")
w("\nThe cloud here is everything behind the plate but the perforated plate, so it also "
  "holds plate material from outside the plug (which lowers v_cm) and none of the "
  "backward ejecta (which raises it).\n")

w("## 5. Convergence with resolution\n")
w("![resolution](resolution.png)\n")
w("| D (spacings) | t/D | particles | steps | v_a/v0 | v_cm/v0 | R | L_a/D | L_r/D | largest projectile fragment | wall s |")
w("|---|---|---|---|---|---|---|---|---|---|---|")
for r in res:
    w(f"| {r['diameter']:g} | {r['t_over_d']:.3f} | {int(r['particles'])} | {int(r['steps'])} | "
      f"{r['v_a_over_v0']:.4f} | {r['v_cm_over_v0']:.4f} | {r['ratio']:.3f} | {r['l_a_over_d']:.3f} | "
      f"{r['l_r_over_d']:.3f} | {r['projectile_largest_fraction']:.3f} | {r['wall_seconds']:.1f} |")
va = [r["v_a_over_v0"] for r in res]
diffs = [abs(b - a) for a, b in zip(va, va[1:])]
w(f"\nSuccessive changes of v_a/v0: " + ", ".join(f"{d:.4f}" for d in diffs)
  + (" — shrinking: converging." if all(b <= a for a, b in zip(diffs, diffs[1:]))
     else " — not monotonically shrinking; the spread over the resolutions is "
     f"{max(va) - min(va):.4f}."))
w("\nt/D differs slightly between resolutions (whole layers), which moves v_a/v0 by "
  "about the slope of §1 times the t/D difference.\n")

w("## Scatter at fixed parameters\n")
w("The default scene rerun with thermal-velocity seeds 1, 2, 3 (T = 10⁻⁴ ε/k_B; everything "
  "else equal) shows how far a single run's measures move by chance:\n")
w("| seed | v_a/v0 | v_cm/v0 | R | largest projectile fragment |")
w("|---|---|---|---|---|")
seeds = [("20261212 (default)", default)] + [
    (str(k), json.loads((out / f"seed{k}/analysis.json").read_text())) for k in (1, 2, 3)]
for name, a in seeds:
    c = a["cloud"]
    w(f"| {name} | {c['v_a_over_v0']:.4f} | {c['v_cm_over_v0']:.4f} | {c['ratio']:.3f} | "
      f"{a['projectile']['largest_fraction']:.3f} |")
vs = [a["cloud"]["v_a_over_v0"] for _, a in seeds]
w(f"\nv_a/v0 spans {max(vs) - min(vs):.4f} over these four runs; differences between "
  "resolutions (§5) smaller than that are not resolved by single runs.\n")

w("## 6. Calibration (κ, r_cut) at t/D = 0.41, 6.5 km/s\n")
w("`hvi-dem calibrate verification/validation/calibrate.toml`: targets are the seed's "
  "finding (largest projectile fragment 5% of its mass) and the plug speed "
  "v_cm/v0 = 0.619 — not measurements.\n")
keys = [k for k in cal[0] if not k.endswith("_target") and k not in ("misfit", "wall_seconds")]
w("| " + " | ".join(keys) + " | misfit | wall s |")
w("|---" * (len(keys) + 2) + "|")
for r in cal:
    w("| " + " | ".join(f"{r[k]:.4g}" for k in keys) + f" | {r['misfit']:.3g} | {r['wall_seconds']:.1f} |")
best = min(cal, key=lambda r: r["misfit"])
w(f"\nBest of {len(cal)} runs: " + ", ".join(f"{k} = {best[k]:.4g}" for k in keys)
  + f", misfit {best['misfit']:.3g}. The Fig. 5 and t/D = 0.05 sweeps above use "
  f"r_cut = {min(cuts):g} (fig5.toml, thin.toml) beside the default {cuts[0]:g}"
  + ("" if abs(best.get("r_cut", min(cuts)) - min(cuts)) < 1e-6 else
     " — **this differs from the calibration's best: update fig5.toml and thin.toml**")
  + ".\n")

w("## Resolution used\n")
w(f"Default scene: {default_summary['particles']} particles, {default_summary['steps']} steps, "
  f"{default_summary['wall_seconds']:.1f} s. Fig. 5 sweep: D = 17 spacings, 4544–18768 "
  "particles per point.\n")
(rep / "README.md").write_text("\n".join(lines) + "\n")
print("wrote", rep / "README.md")
