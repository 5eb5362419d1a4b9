"""Work–precision sweep of the canonical impact: error against wall-clock time for
hvi-dem and for LAMMPS on identical decks.

For each dt in DTS both codes integrate impact.toml to the same horizon (2 τ) with the
same thermo interval; we record
  - wall-clock seconds of the whole process (`hvi-dem run`, `lmp -in in.lammps`),
    the fastest of REPEATS runs, interleaved over all points (the machine is shared);
  - ledger drift: max over thermo rows of |E − E₀|/|E₀|, E = kinetic + contact + bond +
    broken-bond energy (for LAMMPS from lammps_ledger.py, which books the broken-bond
    energy LAMMPS does not tally);
  - trajectory error at the horizon against the same code's run at the smallest dt / 16:
    max and RMS over particles of |x − x_ref| (σ).
Writes table.tsv and work-precision.png here. Run through regenerate.sh.
"""

import math
import os
import pathlib
import re
import subprocess
import sys
import time
import json

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
WORK = ROOT / "target" / "work-precision"
BIN = pathlib.Path(os.environ.get("HVI_DEM_BIN", ROOT / "target" / "release" / "hvi-dem"))
DTS = [0.008, 0.004, 0.002, 0.001, 0.0005, 0.00025]
REF_DT = DTS[-1] / 16
HORIZON = 2.0  # τ
THERMO_DT = 0.04  # τ between ledger samples
REPEATS = 7


def lammps_venv():
    for v in [os.environ.get("LAMMPS_VENV"), ROOT / "target" / "lammps-venv"]:
        if v and (pathlib.Path(v) / "bin" / "lmp").exists():
            return pathlib.Path(v)
    return None


def lmp_binary(venv):
    """The LAMMPS executable itself: the wheel's bin/lmp is a Python launcher whose start-up
    would be timed with the run."""
    real = sorted(venv.glob("lib/python3*/site-packages/lammps/lmp"))
    return real[0] if real else venv / "bin" / "lmp"


def scene_text(dt):
    steps = round(HORIZON / dt)
    thermo = round(THERMO_DT / dt)
    text = (HERE / "impact.toml").read_text()
    for key, value in [("dt", repr(dt)), ("steps", steps), ("thermo_every", thermo), ("dump_every", steps)]:
        text, n = re.subn(rf"(?m)^{key} = .*$", f"{key} = {value}", text)
        assert n == 1, key
    return text, steps, thermo


def last_frame(path):
    """id -> (x, y, z) of the last frame of a LAMMPS-style text dump."""
    lines = path.read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP"))
    cols = lines[start + 8].split()[2:]
    ix, iy, iz, iid = (cols.index(c) for c in ("x", "y", "z", "id"))
    n = int(lines[start + 3])
    out = {}
    for l in lines[start + 9:start + 9 + n]:
        f = l.split()
        out[int(f[iid])] = (float(f[ix]), float(f[iy]), float(f[iz]))
    return out


def trajectory_error(a, b):
    d = [math.dist(a[i], b[i]) for i in a]
    return max(d), math.sqrt(sum(v * v for v in d) / len(d))


def timed(cmd, cwd=None, env=None, repeats=REPEATS):
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
        best = min(best, time.perf_counter() - t)
        if p.returncode != 0:
            sys.exit(f"{' '.join(map(str, cmd))} failed:\n{p.stderr}")
    return best


def hvi_run(dt, repeats=REPEATS):
    tag = WORK / f"hvi-{dt:g}"
    tag.mkdir(parents=True, exist_ok=True)
    text, steps, _ = scene_text(dt)
    (tag / "scene.toml").write_text(text)
    cmd = dict(cmd=[BIN, "run", tag / "scene.toml", "--out", tag / "out", "--force"])
    wall = timed(**cmd, repeats=repeats)
    rows = (tag / "out" / "thermo.tsv").read_text().splitlines()
    col = rows[0].split("\t").index("rel_error")
    drift = max(float(r.split("\t")[col]) for r in rows[1:])
    summary = json.loads((tag / "out" / "summary.json").read_text())
    return dict(dt=dt, steps=steps, wall=wall, drift=drift, breaks=summary["bonds_broken"],
                frame=last_frame(tag / "out" / "dump.lammpstrj"), timing=cmd)


def lammps_run(dt, venv, repeats=REPEATS, ledger=True):
    tag = WORK / f"lammps-{dt:g}"
    tag.mkdir(parents=True, exist_ok=True)
    text, steps, thermo = scene_text(dt)
    (tag / "scene.toml").write_text(text)
    deck = tag / "deck"
    subprocess.run([BIN, "deck", tag / "scene.toml", "--out", deck], check=True, capture_output=True)
    env = dict(os.environ, LD_LIBRARY_PATH=str(venv / "lib"))
    cmd = dict(cmd=[lmp_binary(venv), "-in", "in.lammps", "-log", "log.lammps", "-screen", "none"], cwd=deck, env=env)
    wall = timed(**cmd, repeats=repeats)
    row = dict(dt=dt, steps=steps, wall=wall, frame=last_frame(deck / "dump.lammpstrj"), timing=cmd)
    if ledger:
        p = subprocess.run([venv / "bin" / "python", HERE / "lammps_ledger.py", deck, str(thermo)], env=env,
                           capture_output=True, text=True, check=True)
        led = json.loads(p.stdout.strip().splitlines()[-1])
        row.update(drift=led["max_rel_ledger_error"], breaks=led["breaks"])
    return row


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    venv = lammps_venv()
    has_deck = subprocess.run([BIN, "deck", "--help"], capture_output=True).returncode == 0
    codes = {"hvi-dem": (lambda dt, **k: hvi_run(dt, **k))}
    missing = None
    if venv is None:
        missing = "LAMMPS not found (set LAMMPS_VENV, or create target/lammps-venv: python3 -m venv target/lammps-venv && target/lammps-venv/bin/pip install lammps mpich)"
    elif not has_deck:
        missing = "this build of hvi-dem has no `deck` subcommand"
    else:
        codes["LAMMPS"] = lambda dt, **k: lammps_run(dt, venv, **k)
    if missing:
        print(f"warning: LAMMPS half skipped: {missing}", file=sys.stderr)
    results = {}
    for name, go in codes.items():
        print(f"{name}: reference at dt = {REF_DT:g}", file=sys.stderr)
        ref = go(REF_DT, repeats=1) if name == "hvi-dem" else go(REF_DT, repeats=1, ledger=False)
        rows = []
        for dt in DTS:
            r = go(dt, repeats=1)
            r["max_err"], r["rms_err"] = trajectory_error(r["frame"], ref["frame"])
            print(f"{name} dt={dt:g}: drift {r['drift']:.3e}, max |Δx| {r['max_err']:.3e}, rms {r['rms_err']:.3e}, breaks {r['breaks']}", file=sys.stderr)
            rows.append(r)
        results[name] = (rows, ref)
    # Timing passes interleaved over every (code, dt), so a burst of load on the shared
    # machine spreads over all points instead of spoiling one; the fastest run counts.
    for _ in range(REPEATS - 1):
        for rows, _ in results.values():
            for r in rows:
                r["wall"] = min(r["wall"], timed(**r["timing"], repeats=1))
    for name, (rows, _) in results.items():
        for r in rows:
            print(f"{name} dt={r['dt']:g}: wall {r['wall']:.3f} s", file=sys.stderr)
    lines = [
        "# work-precision: verification/work-precision/impact.toml (2712 particles, 7244 bonds), horizon 2 tau, ledger sampled every 0.04 tau",
        f"# trajectory error at the horizon against the same code at dt = {REF_DT:g} (smallest dt / 16); wall = fastest of {REPEATS} whole-process runs, interleaved",
        "code\tdt\tsteps\twall_s\tledger_drift\tmax_traj_error\trms_traj_error\tbreaks",
    ]
    for name, (rows, _) in results.items():
        for r in rows:
            lines.append(f"{name}\t{r['dt']:g}\t{r['steps']}\t{r['wall']:.4f}\t{r['drift']:.4e}\t{r['max_err']:.4e}\t{r['rms_err']:.4e}\t{r['breaks']}")
    if "LAMMPS" in results:
        version = (WORK / f"lammps-{DTS[0]:g}" / "deck" / "log.lammps").read_text().splitlines()[0]
        shown = venv.relative_to(ROOT) if venv.is_relative_to(ROOT) else venv
        lines.append(f"# LAMMPS: {version.strip()}, serial, from {shown}")
        a, b = results["hvi-dem"][1]["frame"], results["LAMMPS"][1]["frame"]
        lines.append(f"# the two references (hvi-dem and LAMMPS at dt = {REF_DT:g}) differ by max |dx| {trajectory_error(a, b)[0]:.3e}")
    else:
        lines.append(f"# LAMMPS half missing: {missing}")
    (HERE / "table.tsv").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    plot(results)


def plot(results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    style = {"hvi-dem": dict(marker="o", color="C0"), "LAMMPS": dict(marker="s", color="C1", linestyle="--")}
    for name, (rows, _) in results.items():
        w = [r["wall"] for r in rows]
        axes[0].loglog(w, [r["drift"] for r in rows], label=name, **style[name])
        axes[1].loglog(w, [r["max_err"] for r in rows], label=f"{name}, max", **style[name])
        axes[1].loglog(w, [r["rms_err"] for r in rows], label=f"{name}, RMS", alpha=0.6, markerfacecolor="none", **style[name])
        for r in rows:
            below = name != "hvi-dem"
            axes[0].annotate(f"{r['dt']:g}", (r["wall"], r["drift"]), fontsize=7, color=style[name]["color"],
                             xytext=(4, -9 if below else 3), textcoords="offset points")
    axes[0].set(xlabel="wall-clock time (s)", ylabel="ledger drift max |E − E₀| / |E₀|", title="Energy ledger (points labelled with dt)")
    axes[1].set(xlabel="wall-clock time (s)", ylabel="|x − x_ref| at t = 2 τ (σ)", title=f"Trajectory vs dt = {REF_DT:g} reference")
    for ax in axes:
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xticks([0.1, 0.2, 0.5, 1, 2, 5], ["0.1", "0.2", "0.5", "1", "2", "5"])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Work–precision, canonical impact (2712 particles, 2 τ)")
    fig.tight_layout()
    fig.savefig(HERE / "work-precision.png", dpi=120)


if __name__ == "__main__":
    main()
