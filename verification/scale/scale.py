#!/usr/bin/env python3
"""A sphere-on-plate impact of 2·10^6 particles through first contact: LAMMPS on 2 MPI
ranks from a native deck, beside hvi-dem on the same scene, and a plan for 10^8.

Generates the impact scene (κ = 100, r_cut = 1.5, rule lammps, impact speed 20, dt = 0.001,
T = 1e-4; the bench's geometry scaled at fixed t/D) at --particles, to run from the
projectile's approach through the moment the surfaces touch (the leading site within r_eq,
the contact cutoff, of the plate's top layer, found from the gap) and --contact-time τ past
it (0.2 τ: at 10^5 particles the first bonds break 0.16 τ after touching), then:

- writes the native deck (`hvi-dem deck --native`: in.lammps alone, LAMMPS builds the
  bodies) and runs `mpirun -np 2 lmp -in in.lammps`, each rank wrapped by this script's
  launcher mode, which reports that rank's own peak resident memory (ru_maxrss). Records
  LAMMPS's setup (whole wall minus Loop time), Loop time, atom-steps/s, "Per MPI rank memory
  allocation", peak RSS per rank, bonds at the start and broken, and first contact: the
  thermo rows carry the lowest projectile z and the highest plate z, and the contact
  energy (E_vdwl) at the last row against step 0;
- writes the data-file deck (`hvi-dem deck`: in.lammps + data.lammps) and measures its size
  (with --deck data it is also the deck LAMMPS runs; --deck both runs both);
- runs `hvi-dem run` (release build) on the same scene for the same steps: loop seconds
  (summary loop_seconds), the rest of the process (building the bodies, analysis, output),
  peak RSS, atom-steps/s;
- writes target/scale/results.md: the table, and a plan for 10^8 particles on a cluster
  computed from the measured per-rank cost, labelled as a plan.

    python3 verification/scale/scale.py            # 2.1e6 particles, native deck (~2.5 min on 2 quiet cores)
    python3 verification/scale/scale.py --quick    # 1e5 particles (under a minute)

LAMMPS + mpirun: $HVI_DEM_LMP with mpirun beside it, else target/lammps-venv/bin
(`cargo test --release` creates it; or python3 -m venv target/lammps-venv &&
target/lammps-venv/bin/pip install lammps mpich); LD_LIBRARY_PATH is set to its lib folder.
"""

import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
from bench import DT, R_EQ, SPEED, geometry, scene  # noqa: E402  the benchmark's impact, scaled


def grid_extent(diameter):
    """Sites of a disc/sphere of `diameter` spacings sit at u = i − (n − 1)/2, i < n =
    floor(diameter) + 1, kept where the squared radius ≤ diameter²/4 (src/build/lattice.rs)."""
    n = math.floor(diameter) + 1
    u = [i - (n - 1) / 2 for i in range(n)]
    return u, 0.25 * diameter * diameter * (1 + 1e-12)


def gap(plate_layers, sphere, z):
    """Vertical centre distance (σ) from the plate's top layer to the projectile's lowest
    site: the sphere's lowest layer is the lowest u_k with some u_i² + u_j² + u_k² ≤ r²."""
    u, r2 = grid_extent(sphere)
    low = min(k for k in u if 2 * min(x * x for x in u) + k * k <= r2)
    return (z + low * R_EQ) - (plate_layers - 1) / 2 * R_EQ


def scene_text(target, contact_time):
    """The scene and its step count: the surfaces touch (the leading site comes within
    r_eq, the contact cutoff, of the plate's top layer) after (gap − r_eq) / (v dt) steps;
    the run goes on for `contact_time` τ of contact after that."""
    plate, layers, sphere, z = geometry(target)
    g = gap(layers, sphere, z)
    touch = (g - R_EQ) / (SPEED * DT)
    steps = math.ceil(touch + contact_time / DT)
    thermo = max(1, steps // 21)
    tag = f"{target / 1e6:g}M" if target >= 1e6 else f"{round(target / 1000)}k"
    text = scene(target, steps, thermo, "Scale impact", f"scale-{tag}", "verification/scale/scale.py")
    return tag, text, {"gap": g, "steps": steps, "contact_time": contact_time, "touch_step": touch, "thermo": thermo,
                       "plate": plate, "layers": layers, "sphere": sphere}


def rank_launcher(argv):
    """`scale.py --rank-rss DIR -- CMD...`: run CMD as one MPI rank (its file descriptors,
    the PMI connection among them, are passed on), then write DIR/rank-R.json with its
    peak resident size (ru_maxrss of the child alone) and exit with its exit code."""
    out, cmd = Path(argv[0]), argv[2:]
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, close_fds=False)
    _, status, usage = os.wait4(p.pid, 0)
    rank = os.environ.get("PMI_RANK", str(os.getpid()))
    (out / f"rank-{rank}.json").write_text(json.dumps(
        {"rank": rank, "max_rss_bytes": usage.ru_maxrss * 1024, "wall": time.perf_counter() - t0}))
    sys.exit(os.waitstatus_to_exitcode(status))


def find_lammps():
    """lmp and mpirun from one venv, with the environment to run them."""
    cands = [os.environ.get("HVI_DEM_LMP"), str(ROOT / "target/lammps-venv/bin/lmp")]
    lmp = next((c for c in cands if c and Path(c).exists()), None)
    if not lmp:
        sys.exit("scale: no LAMMPS found; set HVI_DEM_LMP or run: python3 -m venv target/lammps-venv && "
                 "target/lammps-venv/bin/pip install lammps mpich")
    mpirun = Path(lmp).parent / "mpirun"
    if not mpirun.exists():
        sys.exit(f"scale: no mpirun beside {lmp}; install mpich into that venv (pip install mpich)")
    env = dict(os.environ)
    lib = Path(lmp).resolve().parent.parent / "lib"
    env["LD_LIBRARY_PATH"] = f"{lib}:{env.get('LD_LIBRARY_PATH', '')}"
    env["OMP_NUM_THREADS"] = "1"
    return lmp, str(mpirun), env


def machine():
    """Load averages and memory now, for the record."""
    mem = dict(l.split(":", 1) for l in Path("/proc/meminfo").read_text().splitlines())
    kb = lambda k: int(mem[k].split()[0]) * 1024
    return {"load": os.getloadavg(), "mem_total": kb("MemTotal"), "mem_available": kb("MemAvailable")}


def busy_processes():
    """The other processes using ≥ 5 % of a core over one second (utime + stime from
    /proc/PID/stat, sampled twice), busiest first; this script left out."""
    def sample():
        out = {}
        for p in Path("/proc").iterdir():
            try:
                text = (p / "stat").read_text()
            except (OSError, ValueError):
                continue
            comm, rest = text[text.index("(") + 1:text.rindex(")")], text[text.rindex(")") + 2:].split()
            out[int(p.name) if p.name.isdigit() else -1] = (comm, int(rest[11]) + int(rest[12]))
        return out
    a = sample()
    time.sleep(1.0)
    b = sample()
    tick = os.sysconf("SC_CLK_TCK")
    use = sorted(((b[k][1] - a[k][1]) / tick, b[k][0]) for k in b if k in a and k != os.getpid())
    busy = [f"{c} {100 * u:.0f} %" for u, c in reversed(use) if u >= 0.05]
    return ", ".join(busy[:6]) or "none above 5 % of a core"


def cpu_busy_seconds():
    """CPU seconds the whole machine has spent busy (user, nice, system, irq, softirq,
    steal of /proc/stat's `cpu` line)."""
    f = Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]
    return sum(int(f[i]) for i in (0, 1, 2, 5, 6, 7)) / os.sysconf("SC_CLK_TCK")


def wait_quiet(minutes, below=0.25):
    """Wait (at most `minutes`) until the other processes keep fewer than `below` cores
    busy over 3 s; return the seconds waited and the cores they kept busy last."""
    t0 = time.perf_counter()
    while True:
        b0 = cpu_busy_seconds()
        time.sleep(3.0)
        busy = (cpu_busy_seconds() - b0) / 3.0
        if busy < below or time.perf_counter() - t0 > 60 * minutes:
            return time.perf_counter() - t0, busy


def run_child(cmd, cwd, env=None, log=None, quiet_minutes=0.0):
    """Run cmd; return (wall seconds, peak RSS bytes of that child alone, output, the
    cores other processes kept busy meanwhile on average: the machine's busy CPU time
    less the child's own, with its descendants, over the wall time). The output is echoed
    to `log` as it comes, so a long run shows progress. With `quiet_minutes`, first waits
    up to that long for the machine to be quiet."""
    if quiet_minutes:
        waited, busy = wait_quiet(quiet_minutes)
        print(f"scale: waited {waited:.0f} s for a quiet machine (others on {busy:.2f} cores)")
    busy0, t0 = cpu_busy_seconds(), time.perf_counter()
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = []
    for line in p.stdout:
        lines.append(line)
        if log:
            log.write(line)
            log.flush()
    _, status, usage = os.wait4(p.pid, 0)
    wall, busy = time.perf_counter() - t0, cpu_busy_seconds() - busy0
    others = max(0.0, busy - usage.ru_utime - usage.ru_stime) / wall
    out = "".join(lines)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"scale: {' '.join(map(str, cmd))} failed ({os.waitstatus_to_exitcode(status)}):\n{out[-3000:]}")
    return wall, usage.ru_maxrss * 1024, out, others


def add_contact_columns(deck_dir, plate_type, proj_type):
    """Put the lowest projectile z and highest plate z on every thermo row of the deck:
    groups by atom type, `bound()` variables, the deck's own thermo columns kept (re-issuing
    thermo_style resets thermo_modify, so that line is repeated after it)."""
    path = deck_dir / "in.lammps"
    lines = path.read_text().splitlines()
    style = next(i for i, l in enumerate(lines) if l.startswith("thermo_style custom"))
    modify = next(l for l in lines if l.startswith("thermo_modify"))
    run = max(i for i, l in enumerate(lines) if l.startswith("run "))
    extra = [
        "# added by verification/scale/scale.py: first contact on every thermo row",
        f"group scale_plate type {plate_type}",
        f"group scale_proj type {proj_type}",
        "variable zlead equal bound(scale_proj,zmin)",
        "variable ztop equal bound(scale_plate,zmax)",
        lines[style] + " v_zlead v_ztop",
        modify,
    ]
    path.write_text("\n".join(lines[:run] + extra + lines[run:]) + "\n")


def lammps_stats(log, ranks):
    """Loop time, atoms, per-rank memory, setup CPU lines and the thermo table of a log."""
    loop = re.search(rf"Loop time of ([0-9.eE+-]+) on {ranks} procs for (\d+) steps with (\d+) atoms", log)
    if not loop:
        sys.exit(f"scale: no 'Loop time ... on {ranks} procs' line in the LAMMPS log")
    mem = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) Mbytes", log)
    cpu = re.findall(r"^\s*(\S+(?: \S+)?) CPU = ([0-9.]+) seconds", log, re.M)
    added = sum(int(x) for x in re.findall(r"^Added (\d+) bonds, new total", log, re.M))  # create_bonds
    read = sum(int(x) for x in re.findall(r"^\s+(\d+) bonds$", log, re.M))  # read_data
    lines = log.splitlines()
    head = max(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
    cols = lines[head].split()
    rows = []
    for l in lines[head + 1:]:
        if l.startswith("Loop time"):
            break
        rows.append(dict(zip(cols, map(float, l.split()))))
    return {"loop": float(loop.group(1)), "steps": int(loop.group(2)), "atoms": int(loop.group(3)),
            "mem_mb": [float(x) for x in mem[-1]] if mem else None, "cpu": cpu, "thermo": rows,
            "bonds_made": f"{added} created by create_bonds" if added else f"{read} read by read_data"}


def data_extent(path):
    """Atom count per type and the plate's highest / projectile's lowest z in a data file,
    read as a check on the gap computed from the geometry."""
    count, ztop, zlow, section = {}, -math.inf, math.inf, None
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s[0].isalpha():
                section = s.split()[0]
                continue
            if section == "Atoms":
                w = s.split()
                t, z = int(w[1]), float(w[5])
                count[t] = count.get(t, 0) + 1
                if t == 1:
                    ztop = max(ztop, z)
                else:
                    zlow = min(zlow, z)
            elif section in ("Velocities", "Bonds"):
                break
    return count, zlow - ztop


def write_deck(d, name, flags, hvi):
    """`hvi-dem deck scene.toml FLAGS --out NAME` in d: seconds, peak RSS, file sizes."""
    seconds, rss, _, _ = run_child([hvi, "deck", "scene.toml", *flags, "--out", name], d)
    return seconds, rss, {f.name: f.stat().st_size for f in (d / name).iterdir() if f.is_file()}


def run_lammps(kind, d, lmp, mpirun, env, ranks, hvi, quiet):
    """Write the `kind` deck ("native" or "data"), run it on `ranks` MPI ranks."""
    deck = d / f"deck-{kind}"
    flags = ["--native"] if kind == "native" else []
    deck_seconds, deck_rss, sizes = write_deck(d, deck.name, flags, hvi)
    ghost = re.search(r"^comm_modify cutoff ([0-9.eE+-]+)", (deck / "in.lammps").read_text(), re.M)
    add_contact_columns(deck, 1, 2)
    rss_dir = deck / "rank-rss"
    rss_dir.mkdir(exist_ok=True)
    for f in rss_dir.iterdir():
        f.unlink()
    before = machine() | {"busy": busy_processes()}
    cmd = [mpirun, "-np", str(ranks), sys.executable, str(Path(__file__).resolve()), "--rank-rss", str(rss_dir), "--",
           lmp, "-in", "in.lammps", "-log", "log.lammps"]
    with open(deck / "screen.txt", "w") as screen:
        wall, _, _, others = run_child(cmd, deck, env, screen, quiet)
    after = machine()
    st = lammps_stats((deck / "log.lammps").read_text(), ranks)
    st["rank_rss"] = sorted(json.loads(f.read_text())["max_rss_bytes"] for f in rss_dir.iterdir())
    if len(st["rank_rss"]) != ranks:
        sys.exit(f"scale: {len(st['rank_rss'])} rank reports in {rss_dir}, expected {ranks}")
    st |= {"kind": kind, "wall": wall, "others": others, "deck_rss": deck_rss, "ghost_cutoff": float(ghost.group(1)) if ghost else None, "deck_seconds": deck_seconds, "sizes": sizes, "before": before, "after": after}
    return st


def run_hvi(d, hvi, quiet):
    """`hvi-dem run` on the scene: loop seconds, the rest of the process, peak RSS."""
    before = machine() | {"busy": busy_processes()}
    wall, rss, _, others = run_child([hvi, "run", "scene.toml", "--out", "run", "--force"], d, quiet_minutes=quiet)
    s = json.loads((d / "run/summary.json").read_text())
    return {"wall": wall, "rss": rss, "others": others, "summary": s, "before": before, "after": machine()}


def contact(st):
    """First contact from the thermo rows: the first row where the leading projectile site
    is within r_eq (the contact cutoff) of the plate's top layer, and E_vdwl there and at
    the end against step 0."""
    rows = st["thermo"]
    first = next((r for r in rows if r["v_zlead"] - r["v_ztop"] < R_EQ), None)
    e0, e1 = rows[0]["E_vdwl"], rows[-1]["E_vdwl"]
    ok = first is not None and e1 > 10 * max(e0, 1e-300)
    return {"ok": ok, "first_row": first, "e0": e0, "e_end": e1,
            "gap0": rows[0]["v_zlead"] - rows[0]["v_ztop"], "gap_end": rows[-1]["v_zlead"] - rows[-1]["v_ztop"],
            "bonds0": rows[0].get("Bonds"), "broken": rows[-1].get("f_BRK[2]")}


def fmt_b(x):
    return f"{x / 1e9:.2f} GB" if x >= 1e9 else f"{x / 1e6:.0f} MB"


def main():
    if sys.argv[1:2] == ["--rank-rss"]:
        return rank_launcher(sys.argv[2:])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", type=int, default=2_100_000, help="target size (the built scene is within ~2 %%)")
    ap.add_argument("--quick", action="store_true", help="1e5 particles, to try it out")
    ap.add_argument("--ranks", type=int, default=2, help="MPI ranks for LAMMPS")
    ap.add_argument("--deck", choices=["native", "data", "both"], default="native",
                    help="which LAMMPS deck runs: the native one (LAMMPS builds the bodies), the data-file one, or both")
    ap.add_argument("--bin", default=str(ROOT / "target/release/hvi-dem"), help="hvi-dem binary")
    ap.add_argument("--work", default=str(ROOT / "target/scale"), help="scratch folder (results.md goes here)")
    ap.add_argument("--contact-time", type=float, default=0.2,
                    help="τ of contact after the surfaces touch (0.2: the first bonds break, at ~0.16)")
    ap.add_argument("--quiet-wait", type=float, default=0.0, metavar="MINUTES",
                    help="before each run wait up to this long for other processes to use < 0.25 cores")
    ap.add_argument("--target-particles", type=float, default=1e8, help="the plan's size")
    ap.add_argument("--report", metavar="MEASURED_JSON",
                    help="only rewrite --work/results.md from a run's measured.json (e.g. target/scale/2.1M/measured.json)")
    a = ap.parse_args()
    if a.report:
        return write_report(json.loads(Path(a.report).read_text()), Path(a.work))
    if a.quick:
        a.particles = 100_000
    build_seconds = None
    if a.bin == str(ROOT / "target/release/hvi-dem"):
        t0 = time.perf_counter()
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
        build_seconds = time.perf_counter() - t0
    lmp, mpirun, lenv = find_lammps()
    version = subprocess.run([lmp, "-h"], env=lenv, capture_output=True, text=True).stdout
    version = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.+?)\n", version)
    version = version.group(1).strip() if version else "unknown version"
    work = Path(a.work).resolve()
    tag, text, geo = scene_text(a.particles, a.contact_time)
    d = work / tag
    d.mkdir(parents=True, exist_ok=True)
    (d / "scene.toml").write_text(text)
    print(f"scale: scene {d / 'scene.toml'}: {geo['steps']} steps, gap {geo['gap']:.4f} σ, surfaces touch at step {geo['touch_step']:.1f}")
    start = machine() | {"busy": busy_processes(), "time": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}

    # The data-file deck: always written, for its size and as a check of the geometry.
    kinds = {"native": ["native"], "data": ["data"], "both": ["native", "data"]}[a.deck]
    lm = {}
    for kind in kinds:
        print(f"scale: LAMMPS, {kind} deck, {a.ranks} ranks …")
        lm[kind] = run_lammps(kind, d, lmp, mpirun, lenv, a.ranks, a.bin, a.quiet_wait)
    if "data" in lm:
        data_deck = lm["data"]
    else:
        secs, rss, sizes = write_deck(d, "deck-data", [], a.bin)
        data_deck = {"deck_seconds": secs, "deck_rss": rss, "sizes": sizes}
    counts, data_gap = data_extent(d / "deck-data/data.lammps")
    if abs(data_gap - geo["gap"]) > 1e-9:
        sys.exit(f"scale: the data file's gap {data_gap} differs from the geometry's {geo['gap']}")
    print("scale: hvi-dem run …")
    hv = run_hvi(d, a.bin, a.quiet_wait)
    s = hv["summary"]
    n = s["particles"]
    for kind, st in lm.items():
        if st["atoms"] != n:
            sys.exit(f"scale: LAMMPS ({kind}) has {st['atoms']} atoms, hvi-dem {n}")
        st["contact"] = contact(st)
        if not st["contact"]["ok"]:
            sys.exit(f"scale: no first contact in the LAMMPS run ({kind}): {st['contact']}")

    command = ("python3 verification/scale/scale.py"
               + (" --quick" if a.quick else f" --particles {a.particles}" if a.particles != 2_100_000 else "")
               + (f" --deck {a.deck}" if a.deck != "native" else "")
               + (f" --quiet-wait {a.quiet_wait:g}" if a.quiet_wait else ""))
    m = {"command": command, "start": start, "version": version, "build_seconds": build_seconds, "ranks": a.ranks,
         "kinds": kinds, "lammps": lm, "hvi": hv, "geometry": geo, "data_deck": data_deck, "target": a.target_particles,
         "counts": {"plate": counts.get(1, 0), "projectile": counts.get(2, 0)}}
    (d / "measured.json").write_text(json.dumps(m, indent=1))
    write_report(m, work)


def write_report(m, work):
    """results.md of the measurements `m` (as saved in measured.json)."""
    start, version, build_seconds, kinds, lm, hv, geo, data_deck, counts = (
        m[k] for k in ["start", "version", "build_seconds", "kinds", "lammps", "hvi", "geometry", "data_deck", "counts"])
    ranks, s = m["ranks"], hv["summary"]
    n = s["particles"]
    report = []
    say = lambda line="": (print(line), report.append(line))
    ref = lm[kinds[0]]
    say(f"# Scale: {n:,} particles through first contact, LAMMPS on {ranks} MPI ranks and hvi-dem")
    say()
    say(f"Measured {start['time']} by `{m['command']}`.")
    say(f"Machine: {os.cpu_count()} cores (shared), {fmt_b(start['mem_total'])} RAM; load average at the start "
        f"{start['load'][0]:.2f} / {start['load'][1]:.2f} / {start['load'][2]:.2f} (1 / 5 / 15 min); "
        f"other processes busy at the start: {start['busy']}.")
    say(f"LAMMPS {version} (PyPI wheel, MPICH), hvi-dem release build"
        + (f" (`cargo build --release` before the runs: {build_seconds:.1f} s, a no-op when up to date; not counted below)."
           if build_seconds is not None else "."))
    say()
    say(f"Scene: plate disc {geo['plate']} spacings across, {geo['layers']} layers ({counts['plate']:,} particles); "
        f"sphere {geo['sphere']} spacings across ({counts['projectile']:,} particles), t/D = {geo['layers']}/{geo['sphere']}; "
        f"κ = 100, r_cut = 1.5, rule lammps, v = {SPEED:g}, dt = {DT:g}, T = 1e-4. "
        f"Gap between the projectile's lowest site and the plate's top layer {geo['gap']:.4f} σ: "
        f"the surfaces touch (centre distance r_eq = {R_EQ:.4f} σ, the contact cutoff) at step "
        f"(gap − r_eq) / (v dt) = {geo['touch_step']:.1f}; the run goes {geo['contact_time']:g} τ past it, "
        f"{geo['steps']} steps.")
    say()
    say("| | " + " | ".join(f"LAMMPS, {k} deck, {ranks} ranks" for k in kinds) + " | hvi-dem, 1 thread |")
    say("|---|" + "---|" * (len(kinds) + 1))
    row = lambda name, cells, h: say(f"| {name} | " + " | ".join(cells) + f" | {h} |")
    ls = [lm[k] for k in kinds]
    hv_rest = hv["wall"] - s["loop_seconds"]
    row("deck written by `hvi-dem deck`", [f"{fmt_bytes_all(st['sizes'])} in {st['deck_seconds']:.1f} s" for st in ls], "—")
    row("whole process, wall", [f"{st['wall']:.1f} s" for st in ls], f"{hv['wall']:.1f} s")
    row("setup (whole − loop)", [f"{st['wall'] - st['loop']:.1f} s" for st in ls],
        f"{hv_rest:.1f} s (bodies, analysis, output)")
    row("setup CPU lines of the log", ["; ".join(f"{k} {v} s" for k, v in st["cpu"]) or "—" for st in ls], "—")
    row("loop", [f"{st['loop']:.2f} s ({st['steps']} steps)" for st in ls], f"{s['loop_seconds']:.2f} s ({s['steps_done']} steps)")
    row("atom-steps/s", [f"{n * st['steps'] / st['loop']:.3e}" for st in ls], f"{n * s['steps_done'] / s['loop_seconds']:.3e}")
    row("per-rank LAMMPS memory allocation (min/avg/max)",
        [" / ".join(f"{x:.0f}" for x in st["mem_mb"]) + " MB" for st in ls], "—")
    row("peak RSS per rank (ru_maxrss)", [" / ".join(fmt_b(x) for x in st["rank_rss"]) for st in ls], fmt_b(hv["rss"]))
    row("peak RSS per particle (all ranks)", [f"{sum(st['rank_rss']) / n:.0f} B" for st in ls], f"{hv['rss'] / n:.0f} B")
    row("bonds at the start", [f"{st['contact']['bonds0']:.0f} ({st['bonds_made']})" for st in ls], f"{s['bonds_initial']}")
    row("bonds broken", [f"{st['contact']['broken']:.0f}" for st in ls], f"{s['bonds_broken']}")
    row("first thermo row in contact (z_lead − z_top < r_eq)",
        [f"step {st['contact']['first_row']['Step']:.0f} ({st['contact']['first_row']['v_zlead'] - st['contact']['first_row']['v_ztop']:.4f} σ)" for st in ls], "—")
    row("E_vdwl at step 0 → last step", [f"{st['contact']['e0']:.4g} → {st['contact']['e_end']:.4g}" for st in ls],
        f"{s['initial']['contact']:.4g} → {s['last']['contact']:.4g}")
    row("other processes during the run (cores busy, average)", [f"{st['others']:.2f}" for st in ls], f"{hv['others']:.2f}")
    row("load average 1 min before / after", [f"{st['before']['load'][0]:.2f} / {st['after']['load'][0]:.2f}" for st in ls],
        f"{hv['before']['load'][0]:.2f} / {hv['after']['load'][0]:.2f}")
    say()
    if "native" in lm:
        say("The native deck draws the thermal velocities with LAMMPS's own `velocity create` and numbers the atoms "
            "in create_atoms order, so it runs another member of the same ensemble: its energies and breaks differ "
            "slightly from hvi-dem's" + (
                f"; the data-file deck starts from hvi-dem's own initial state and broke {lm['data']['contact']['broken']:.0f} "
                f"bonds to hvi-dem's {s['bonds_broken']}." if "data" in lm else "."))
        say()
    say(f"Data-file deck of this scene (`hvi-dem deck`, measured): data.lammps {data_deck['sizes']['data.lammps']:,} B = "
        f"{data_deck['sizes']['data.lammps'] / n:.0f} B per particle, written in {data_deck['deck_seconds']:.1f} s "
        f"(peak RSS {fmt_b(data_deck['deck_rss'])})"
        + (f"; the native in.lammps is {lm['native']['sizes']['in.lammps']:,} B whatever the size." if "native" in lm else "."))
    say()
    plan(say, ref, data_deck, n, ranks, m["target"], geo)
    work.mkdir(parents=True, exist_ok=True)
    (work / "results.md").write_text("\n".join(report) + "\n")
    print(f"\nwritten {work / 'results.md'}")


def fmt_bytes_all(sizes):
    return ", ".join(f"{k} {v:,} B" for k, v in sorted(sizes.items()) if k.endswith(".lammps") and not k.startswith("log"))


def plan(say, st, data_deck, n, ranks, big, geo):
    """The 10^8 plan: ranks at 1–4·10^5 particles each, memory per rank from the measured
    peak RSS per particle per rank, wall time from the measured per-particle-step cost of a
    rank. Assumptions are stated, nothing here is measured at 10^8."""
    per_rank = n / ranks
    data_bpp, writer_pp = data_deck["sizes"]["data.lammps"] / n, data_deck["deck_rss"] / n
    rss_pp = max(st["rank_rss"]) / per_rank  # bytes per particle held by one rank, peak
    alloc_pp = st["mem_mb"][2] * 1e6 / per_rank  # LAMMPS's own per-rank allocation, per particle
    cost = st["loop"] * ranks / (n * st["steps"])  # rank-seconds per particle-step
    setup_pp = (st["wall"] - st["loop"]) / per_rank  # setup seconds per particle of a rank
    f = (big / 21719.0) ** (1 / 3)
    full = round(1500 * f / ((1e5 / 21719.0) ** (1 / 3)))  # the bench's 1500 steps at 1e5, scaled with D
    say(f"## Plan (not a result): {big:.0e} particles on a cluster")
    say()
    say(f"Everything in this section is extrapolated from the {ranks}-rank run above "
        f"({st['kind']} deck, {n:,} particles, {per_rank:,.0f} per rank); none of it has been run.")
    say()
    say("Measured inputs, per rank:")
    say()
    say(f"- cost: {cost:.3e} rank-seconds per particle-step (loop {st['loop']:.2f} s × {ranks} ranks / "
        f"({n:,} particles × {st['steps']} steps)) = {1 / cost:.3e} particle-steps/s per rank;")
    say(f"- memory: peak RSS {rss_pp:.0f} B per particle a rank owns (largest rank), of which LAMMPS's own per-rank "
        f"allocation reports {alloc_pp:.0f} B;")
    say(f"- setup (building the bodies, MPI start-up, first neighbour list): {setup_pp * 1e6:.2f} s per 10^6 particles of a rank.")
    say()
    say("Assumptions: ranks are cores of nodes like this machine's; ideal weak scaling — each rank's cost per "
        "particle-step stays the measured one, with no communication cost beyond the measured run's (so the times "
        "are lower bounds); every rank holds its share of the particles, which needs load balancing (`comm_style "
        "tiled` with `balance rcb`): a plain grid of sub-domains over the box leaves the ranks over the empty "
        "space around the sphere and above the plate nearly empty; memory per rank scales with the particles it "
        "owns, at the measured bytes per particle (a smaller rank holds relatively more ghost atoms, below). "
        f"The scene is the same one scaled: the gap, so the steps through first contact, does not grow "
        f"({geo['steps']} steps). A full impact is taken as the bench's 1500 steps at 10^5 particles grown with "
        f"D ∝ N^(1/3) (the bench itself runs 1500 steps at every size): {full:,} steps at {big:.0e}.")
    say()
    c = st["ghost_cutoff"] / R_EQ  # ghost shell, in lattice spacings
    say(f"Ghost atoms: a cubic sub-domain of p particles is L = p^(1/3) spacings across and also holds the "
        f"ghosts within the deck's `comm_modify cutoff` {st['ghost_cutoff']:g} σ = {c:.2f} spacings of it, "
        f"((L + 2·{c:.2f})³ − L³) of them. The measured run split the scene in two slabs, so its ghosts were few; "
        "the memory column counts owned particles only, the next counts each ghost at the cost of an owned one "
        "(an upper bound: a ghost carries no neighbour list).")
    say()
    say("| particles per rank | ranks | ghosts / owned | memory per rank | with ghosts (bound) | total memory | "
        "first contact, loop | setup | full impact, loop |")
    say("|---|---|---|---|---|---|---|---|---|")
    for ppr in (1e5, 2e5, 4e5):
        r = math.ceil(big / ppr)
        side = ppr ** (1 / 3)
        g = ((side + 2 * c) ** 3 - side ** 3) / side ** 3
        t_contact = cost * ppr * geo["steps"]
        t_full = cost * ppr * full
        say(f"| {ppr:.0e} | {r:,} | {g:.2f} | {fmt_b(rss_pp * ppr)} | {fmt_b(rss_pp * ppr * (1 + g))} | "
            f"{fmt_b(rss_pp * big)} | {t_contact:.1f} s | {setup_pp * ppr:.1f} s | {t_full / 60:.1f} min |")
    say()
    say(f"The deck: the native in.lammps is a few kB at any size; the data-file deck measured here is "
        f"{data_bpp:.0f} B per particle, so {fmt_b(data_bpp * big)} at {big:.0e} particles, written by one "
        f"process (`hvi-dem deck` holds the whole system and the text: peak RSS {writer_pp:.0f} B per particle "
        f"measured here, {fmt_b(writer_pp * big)}) and read by `read_data` through rank 0. The native deck removes both: each "
        "rank creates only the atoms inside its own sub-domain.")


if __name__ == "__main__":
    main()
