"""Plots and the Markdown report of the LAMMPS cross-check (run by report.sh).

usage: report.py WORK OUT SCENE...

WORK/SCENE holds scene.toml, hvi/ (hvi-dem run), serial/ and envelope/ (LAMMPS runs),
envelope.kind and cmp/compare.tsv (from `hvi-dem compare`). Writes OUT/SCENE.png and
OUT/README.md.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HORIZON = 1e-6
FLOOR = 1e-20  # where exact zeros are drawn on the log axis


def table(path):
    lines = Path(path).read_text().splitlines()
    head = lines[0].split("\t")
    return [dict(zip(head, l.split("\t"))) for l in lines[1:] if l.strip()]


def lammps_thermo(log):
    rows, head = [], None
    for l in Path(log).read_text().splitlines():
        t = l.split()
        if t[:1] == ["Step"]:
            head = t
            continue
        if l.startswith("Loop time"):
            head = None
        if head and len(t) == len(head):
            try:
                rows.append(dict(zip(head, map(float, t))))
            except ValueError:
                pass
    return rows


def first(points, key, threshold):
    for p in points:
        if float(p[key]) >= threshold:
            return float(p["time"])
    return None


def fmt(v):
    return "not reached" if v is None else f"t = {v:g} τ"


def main():
    work, out, scenes = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3:]
    out.mkdir(parents=True, exist_ok=True)
    summary, sections = [], []
    for s in scenes:
        d = work / s
        pts = table(d / "cmp/compare.tsv")
        kind = (d / "envelope.kind").read_text().strip()
        t = [float(p["time"]) for p in pts]
        col = lambda k: [max(float(p[k]), FLOOR) for p in pts]  # noqa: E731
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharex=True)
        for ax, q, unit in ((axes[0], "dx", "σ"), (axes[1], "dv", "σ/τ")):
            ax.semilogy(t, col(q), "o-", ms=3, color="tab:red", label="hvi-dem – LAMMPS")
            ax.semilogy(t, col("env_" + q), "s-", ms=3, color="tab:blue", label=f"LAMMPS – LAMMPS ({kind})")
            ax.semilogy(t, col("bound_" + q), "--", color="grey", label="bound")
            ax.axhline(HORIZON if q == "dx" else HORIZON, color="black", lw=0.5, ls=":")
            ax.set_xlabel("simulated time (τ)")
            ax.set_ylabel(f"max |Δ{q[1]}| ({unit})")
            ax.grid(True, which="major", alpha=0.3)
        axes[0].set_title(f"{s}: positions")
        axes[1].set_title(f"{s}: velocities")
        axes[0].legend(fontsize=8, loc="lower right")
        fig.text(0.01, 0.01, f"exact zeros drawn at {FLOOR:g}", fontsize=7, color="grey")
        fig.tight_layout()
        fig.savefig(out / f"{s}.png", dpi=100)
        plt.close(fig)

        hvi = table(d / "hvi/thermo.tsv")
        l1 = lammps_thermo(d / "serial/log.lammps")
        l2 = lammps_thermo(d / "envelope/log.lammps")
        bonded = "Bonds" in (l1[0] if l1 else {})
        brk = lambda r: int(r.get("f_BRK[2]", 0))  # noqa: E731
        mism = [int(h["step"]) for h, a in zip(hvi, l1) if int(h["breaks"]) != brk(a)]
        mism2 = [int(a["Step"]) for a, b in zip(l1, l2) if brk(a) != brk(b)]
        breaks = (int(hvi[-1]["breaks"]), brk(l1[-1]), brk(l2[-1])) if bonded else (0, 0, 0)
        mx = max(float(p["dx"]) for p in pts)
        mv = max(float(p["dv"]) for p in pts)
        ex = max(float(p["env_dx"]) for p in pts)
        ev = max(float(p["env_dv"]) for p in pts)
        h1, h2 = first(pts, "dx", HORIZON), first(pts, "env_dx", HORIZON)
        verdict = (d / "compare.txt").read_text().splitlines()
        verdict = next((l for l in verdict if l.startswith(("within", "leaves"))), "")
        summary.append(
            f"| [{s}](#{s}) | {mx:.2e} / {mv:.2e} | {ex:.2e} / {ev:.2e} | {fmt(h1)} | {fmt(h2)} "
            f"| {breaks[0]} / {breaks[1]} / {breaks[2]} |"
        )
        agree = (
            "identical at every thermo row"
            if not mism
            else f"first differs at step {mism[0]} (LAMMPS–LAMMPS first differ at step {mism2[0] if mism2 else 'never'})"
        )
        sections.append(
            f"## {s}\n\n![{s}]({s}.png)\n\n"
            f"- max |Δx| {mx:.3e} σ, max |Δv| {mv:.3e} σ/τ (hvi-dem – LAMMPS serial); "
            f"{ex:.3e} σ, {ev:.3e} σ/τ ({kind}).\n"
            f"- divergence horizon (|Δx| ≥ {HORIZON:g} σ): hvi-dem – LAMMPS {fmt(h1)}; "
            f"LAMMPS – LAMMPS {fmt(h2)}.\n"
            f"- `hvi-dem compare`: {verdict}\n"
            f"- bonds broken: hvi-dem {breaks[0]}, LAMMPS {breaks[1]}, envelope run {breaks[2]}; "
            f"cumulative count {agree}.\n"
        )
    text = [
        "# LAMMPS cross-check: error against simulated time",
        "",
        "Regenerate with `verification/lammps/report.sh` (writes the decks, runs LAMMPS and",
        "hvi-dem, compares with `hvi-dem compare`, plots with matplotlib). Each plot shows the",
        "largest position and velocity difference over all particles at every dump step:",
        "hvi-dem against LAMMPS serial (red), LAMMPS serial against its envelope run (blue),",
        "and the bound `max(30 × running max of the envelope, n·u·X)` (dashed); the dotted",
        "line is the 1e-6 σ horizon. docs/lammps.md derives the bound. `impact-long` is the",
        "impact scene run for 8000 steps to reach the horizon, and `default` the embedded",
        "default scene (16,736 particles, 3000 steps); neither is part of the test.",
        "",
        "| scene | hvi-dem–LAMMPS max \\|Δx\\| / \\|Δv\\| | LAMMPS–LAMMPS max \\|Δx\\| / \\|Δv\\| "
        "| horizon hvi-dem–LAMMPS | horizon LAMMPS–LAMMPS | broken: hvi-dem / LAMMPS / envelope |",
        "|---|---|---|---|---|---|",
        *summary,
        "",
        *sections,
    ]
    (out / "README.md").write_text("\n".join(text))


if __name__ == "__main__":
    main()
