"""The lattice's shock Hugoniot along [100]: planar flyer-on-target impacts
(scenes/hugoniot.toml) at several flyer speeds and two target widths, the shock front's
speed u_s against the particle speed u_p, beside aluminium's u_s = c0 + s·u_p.

Usage: hugoniot.py HVI_DEM_BINARY OUT_DIR
  → OUT_DIR/hugoniot.csv, OUT_DIR/hugoniot.png, OUT_DIR/hugoniot.md (runs kept in
    OUT_DIR/runs/, reused when rerun)

Measurement, per run (flyer speed v, symmetric impact of equal lattices):
- target layers are numbered from the impact face, k = round((z_top − z_0)/r_eq) from the
  initial positions; the axial particle speed of layer k is u_k = mean(−v_z) over it;
- u_p, the particle speed behind the front, is the mean of u_k over the three layers at
  the impact face, averaged over the measured frames (standard error over frames;
  successive frames are correlated, so it is a lower bound);
- the leading edge is the deepest layer with u_k > v/4 (half the symmetric-impact
  particle speed v/2); its depth is k·r_eq (Lagrangian: the material ahead is at rest, so
  its rate of advance is a front speed); u_s(leading edge) is the least-squares slope of
  that depth against time over the frames with the edge between 5 layers and 80% of the
  target (standard error from the regression's residuals, N = frames);
- the momentum front X = Σ_k u_k·r_eq / u_p is the depth a steady shock carrying the
  target's momentum would have reached; its slope u_s(momentum) = p/(ρ0·u_p), with p the
  interface pressure, is the speed the jump condition p = ρ0·u_s·u_p assigns.
Physical units: u (km/s) = u (σ/τ) · U, with U = c / sqrt(72 ε/m) and c = c_L = 6.42 km/s
(`velocity_scale = "c_L"`, the default) or c = c0 = 5.35 km/s (`"c0"`); see src/units.rs.
"""

import math
import subprocess
import sys
from pathlib import Path

R_EQ = 2 ** (1 / 6)
C_C = math.sqrt(72.0)  # lattice compressive speed sqrt(72 ε/m), σ/τ (ε = m = 1)
# Aluminium Hugoniots u_s = c0 + s·u_p (LASL Shock Hugoniot Data, Marsh ed., 1980, as
# quoted for 6061 and 2024); c_L = 6.42 km/s (handbook, pure Al).
AL = {"6061 (ρ0 2.70)": (5.35, 1.34), "2024 (ρ0 2.785)": (5.33, 1.34)}
SCALES = {"c_L": 6.42, "c0": 5.35}
SPEEDS = [1.3, 2.6, 5.3, 7.9, 10.6, 15.9, 21.1]  # flyer speeds (σ/τ): ≈1–16 km/s by c_L
WIDTHS = [10, 20]
TARGET_LAYERS = 40


def scene_text(template, width, v):
    dt = 0.001 if v <= 10 else 0.0005
    # Long enough for the front to cross 80% of the target at u_s ≥ c_c, plus the gap.
    end = 1.5 / v + 0.8 * TARGET_LAYERS * R_EQ / C_C + 0.5
    every = max(1, round(end / dt / 80))
    out = []
    for line in template.splitlines():
        if line.startswith("shape = { kind = \"block\""):
            line = line.replace("nx = 12, ny = 12", f"nx = {width}, ny = {width}")
        elif line.startswith("velocity = "):
            line = f"velocity = [0.0, 0.0, {-v}]"
        elif line.startswith("dt = "):
            line = f"dt = {dt}"
        elif line.startswith("end_time = "):
            line = f"end_time = {end:.4f}"
        elif line.startswith("dump_every = "):
            line = f"dump_every = {every}"
        elif line.startswith("name = "):
            line = f'name = "hugoniot_w{width}_v{v}"'
        out.append(line)
    return "\n".join(out) + "\n"


def frames(path):
    """Yield (step, ids, types, z, vz) of each dump frame."""
    lines = path.read_text().split("\n")
    i = 0
    while i < len(lines) and lines[i].startswith("ITEM: TIMESTEP"):
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        rows = lines[i + 9 : i + 9 + n]
        t, z, vz = [], [], []
        for r in rows:
            f = r.split()
            t.append(int(f[1]))
            z.append(float(f[4]))
            vz.append(float(f[7]))
        yield step, t, z, vz
        i += 9 + n


def fit(x, y):
    """Least-squares slope, its standard error, intercept."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    b = sum((a - mx) * (c - my) for a, c in zip(x, y)) / sxx
    a0 = my - b * mx
    res = sum((c - a0 - b * a) ** 2 for a, c in zip(x, y))
    se = math.sqrt(res / (n - 2) / sxx) if n > 2 else float("nan")
    return b, se, a0


def measure(run, v, dt):
    """(u_s by the leading edge, its se, u_s by the momentum front, its se, u_p,
    its se, frames N)."""
    fr = list(frames(run / "dump.lammpstrj"))
    _, t0, z0, _ = fr[0]
    tgt = [i for i, t in enumerate(t0) if t == 1]
    top = max(z0[i] for i in tgt)
    layer = {i: round((top - z0[i]) / R_EQ) for i in tgt}
    nl = max(layer.values()) + 1
    times, half, mom, plateau = [], [], [], []
    for step, _, _, vz in fr[1:]:
        s = [0.0] * nl
        c = [0] * nl
        for i in tgt:
            s[layer[i]] += -vz[i]
            c[layer[i]] += 1
        u = [s[k] / c[k] for k in range(nl)]
        front = max((k for k in range(nl) if u[k] > v / 4), default=-1)
        if 5 <= front <= 0.8 * nl:
            times.append(step * dt)
            half.append(front * R_EQ)
            plateau.append(sum(u[:3]) / 3)
            mom.append(sum(u) * R_EQ)
    n = len(plateau)
    up = sum(plateau) / n
    up_se = math.sqrt(sum((p - up) ** 2 for p in plateau) / (n - 1) / n)
    us, us_se, _ = fit(times, half)
    # Momentum front: target momentum per column over u_p, Σ_k u_k·r_eq / u_p.
    um, um_se, _ = fit(times, [x / up for x in mom])
    return us, us_se, um, um_se, up, up_se, n


def main():
    binary, out = Path(sys.argv[1]), Path(sys.argv[2])
    root = Path(__file__).resolve().parent.parent
    template = (root / "scenes/hugoniot.toml").read_text()
    (out / "runs").mkdir(parents=True, exist_ok=True)
    rows = []
    for w in WIDTHS:
        for v in SPEEDS:
            name = f"w{w}_v{v}"
            scene = out / "runs" / f"{name}.toml"
            text = scene_text(template, w, v)
            run = out / "runs" / name
            stale = not scene.is_file() or scene.read_text() != text
            if stale or not (run / "summary.json").is_file():
                scene.write_text(text)
                subprocess.run([str(binary), "run", str(scene), "--out", str(run), "--force"],
                               check=True, stdout=subprocess.DEVNULL)
            dt = 0.001 if v <= 10 else 0.0005
            us, us_se, um, um_se, up, up_se, n = measure(run, v, dt)
            rows.append((w, v, up, up_se, us, us_se, n, um, um_se))
            print(f"width {w}, v {v}: u_p = {up:.4f} ± {up_se:.4f}, u_s = {us:.4f} ± {us_se:.4f} (momentum front {um:.4f} ± {um_se:.4f}) σ/τ (N = {n} frames)")
    write(out, rows)


def write(out, rows):
    head = "width,v_flyer,u_p,u_p_se,u_s,u_s_se,frames,u_s_momentum,u_s_momentum_se"
    for sc in SCALES:
        head += f",u_p_km_s_{sc},u_s_km_s_{sc},u_s_se_km_s_{sc},al6061_u_s_km_s_{sc}"
    lines = [head]
    c0, s0 = AL["6061 (ρ0 2.70)"]
    for r in rows:
        w, v, up, ups, us, uss, n, um, ums = r
        cells = list(r)
        for c in SCALES.values():
            u = c / C_C
            cells += [up * u, us * u, uss * u, c0 + s0 * up * u]
        lines.append(",".join(f"{x:.6g}" if isinstance(x, float) else str(x) for x in cells))
    (out / "hugoniot.csv").write_text("\n".join(lines) + "\n")
    md = ["| width (spacings) | flyer v (σ/τ) | u_p (σ/τ) | u_s leading edge (σ/τ) | u_s momentum front (σ/τ) | frames N | u_p; u_s (km/s) by c_L | Al 6061 u_s at that u_p | u_p; u_s (km/s) by c0 | Al 6061 u_s at that u_p |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for w, v, up, ups, us, uss, n, um, ums in rows:
        cells = [str(w), f"{v}", f"{up:.3f} ± {ups:.3f}", f"{us:.3f} ± {uss:.3f}", f"{um:.3f} ± {ums:.3f}", str(n)]
        for c in SCALES.values():
            u = c / C_C
            cells += [f"{up*u:.2f}; {us*u:.2f} ± {uss*u:.2f}", f"{c0 + s0*up*u:.2f}"]
        md.append("| " + " | ".join(cells) + " |")
    # Linear fits u_s = a + b·u_p per width and measure (reduced units; b does not
    # depend on the velocity unit, a scales with it).
    md.append("")
    for w in sorted({r[0] for r in rows}):
        rs = [r for r in rows if r[0] == w]
        for col, what in [(4, "leading edge"), (7, "momentum front")]:
            b, bse, a = fit([r[2] for r in rs], [r[col] for r in rs])
            md.append(f"- width {w}, {what}: least-squares u_s = a + b·u_p over {len(rs)} speeds: a = {a:.3f} σ/τ "
                      f"(= {a*6.42/C_C:.2f} km/s by c_L, {a*5.35/C_C:.2f} km/s by c0; aluminium c0 = 5.35), "
                      f"b = {b:.3f} ± {bse:.3f} (aluminium s = 1.34).")
    # Width comparison, speed by speed: difference over its combined standard error.
    md.append("")
    md.append("Narrow minus wide target, u_s (σ/τ), z = difference / combined standard error:")
    md.append("")
    md.append("| flyer v (σ/τ) | leading edge | z | momentum front | z |")
    md.append("|---|---|---|---|---|")
    for v in SPEEDS:
        a = [r for r in rows if r[1] == v]
        if len(a) == 2:
            cells = [f"{v}"]
            for col in (4, 7):
                d = a[0][col] - a[1][col]
                se = math.hypot(a[0][col + 1], a[1][col + 1])
                cells += [f"{d:+.3f} ± {se:.3f}", f"{d/se:+.1f}"]
            md.append("| " + " | ".join(cells) + " |")
    (out / "hugoniot.md").write_text("\n".join(md) + "\n")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, (sc, c) in zip(axes, SCALES.items()):
        u = c / C_C
        for w, m in zip(sorted({r[0] for r in rows}), ["o", "s"]):
            rs = [r for r in rows if r[0] == w]
            ax.errorbar([r[2] * u for r in rs], [r[4] * u for r in rs],
                        xerr=[r[3] * u for r in rs], yerr=[r[5] * u for r in rs],
                        fmt=m, capsize=3, label=f"leading edge, {w}×{w} across")
            ax.errorbar([r[2] * u for r in rs], [r[7] * u for r in rs],
                        xerr=[r[3] * u for r in rs], yerr=[r[8] * u for r in rs],
                        fmt=m, mfc="none", capsize=3, label=f"momentum front, {w}×{w} across")
        xs = [0, max(r[2] for r in rows) * u * 1.05]
        for (name, (c0, s)), ls in zip(AL.items(), ["k--", "k:"]):
            ax.plot(xs, [c0 + s * x for x in xs], ls, label=f"Al {name}: {c0} + {s}·u_p")
        ax.set_title(f"velocity unit by {sc} = {c} km/s (± standard error)", fontsize=9)
        ax.set_yscale("log")
        ax.set_xlabel("u_p (km/s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("u_s (km/s)")
    fig.tight_layout()
    fig.savefig(out / "hugoniot.png", dpi=120)


if __name__ == "__main__":
    main()
