#!/usr/bin/env python3
"""L3 of the native deck: an ensemble of LAMMPS runs of `hvi-dem deck --native` (members
differ in the scene seed, so in LAMMPS's thermal velocities) against hvi-dem's own
ensemble of the same scene, with the conformance kit's L3 tests.

    python3 verification/native/l3.py [MEMBERS]     (default 8; writes results.md here)

Steps, all in target/native-l3/:
1. suite/native-impact/: a one-case conformance suite (docs/ports.md) of impact.toml, its
   members seeded impact.seed + K, each with the native deck as its in.lammps (no
   data.lammps); levels = ["L3"] only, since the native deck's thermal velocities are
   not hvi-dem's and no trajectory level can apply.
2. port/: verification/conformance/run-lammps.sh runs every member (serial LAMMPS, two
   at a time) and converts its output to port files.
3. The native deck's atom ids are LAMMPS's. Each member's dump and bond list are
   renumbered to hvi-dem's ids by matching the step-0 positions to those of hvi-dem's
   data deck of the same scene (hvi/member-K/data.lammps), to 1e-9 σ; the L3 observables
   need hvi-dem's ids only to tell projectile from plate.
4. `hvi-dem conformance check suite port --runs 1` runs hvi-dem's ensemble (seeds
   impact.seed + REFERENCE_SEEDS + K) and the L3 tests (Welch and KS per observable, KS
   on pooled fragment sizes, Holm at α = 0.01). One bound run is enough: no trajectory
   level is judged.
Then results.md: the L3 verdict, every test, and mean ± standard error of each energy
observable on both sides.
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CASE = "native-impact"
MATCH = 1e-9


def die(msg):
    print(f"l3.py: {msg}", file=sys.stderr)
    sys.exit(2)


def sh(*cmd, quiet=True):
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL if quiet else None)
    if r.returncode != 0:
        die(f"`{' '.join(cmd)}` failed (exit {r.returncode})")


def data_atoms(path):
    """id -> (type, (x, y, z)) of a data file's Atoms section (atom_style bond)."""
    atoms, section = {}, None
    with open(path) as f:
        for ln in f:
            t = ln.split()
            if not t:
                continue
            if t[0] in ("Atoms", "Velocities", "Bonds", "Masses"):
                section = t[0]
            elif section == "Atoms" and len(t) >= 6:
                atoms[int(t[0])] = (int(t[1]), tuple(float(v) for v in t[3:6]))
    return atoms


def frames(path):
    """The frames of a text dump: (header lines, column names, rows of words)."""
    with open(path) as f:
        lines = f.read().splitlines()
    out, k = [], 0
    while k < len(lines):
        n = int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        out.append((lines[k:k + 9], cols, [ln.split() for ln in lines[k + 9:k + 9 + n]]))
        k += 9 + n
    return out


def relabel(member, port_dir, hvi_data):
    """Renumber the member's dump and bonds.tsv to hvi-dem's ids; the worst match (σ)."""
    ref = data_atoms(hvi_data)
    grid = {}
    for i, (_, x) in ref.items():
        grid.setdefault(tuple(round(c * 1e3) for c in x), []).append(i)
    dump = os.path.join(port_dir, "dump.lammpstrj")
    fr = frames(dump)
    head, cols, rows = fr[0]
    ci, ct, cx = cols.index("id"), cols.index("type"), cols.index("x")
    if len(rows) != len(ref):
        die(f"{dump}: {len(rows)} atoms at step 0, hvi-dem's system has {len(ref)}")
    new, worst, taken = {}, 0.0, set()
    for r in rows:
        x = tuple(float(v) for v in r[cx:cx + 3])
        key = tuple(round(c * 1e3) for c in x)
        best = (math.inf, None)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for i in grid.get((key[0] + dx, key[1] + dy, key[2] + dz), []):
                        d = math.dist(x, ref[i][1])
                        if d < best[0]:
                            best = (d, i)
        d, i = best
        if d > MATCH or i in taken or ref[i][0] != int(r[ct]):
            die(f"{dump}: LAMMPS atom {r[ci]} at {x} matches no hvi-dem atom of its type within {MATCH} σ")
        taken.add(i)
        new[r[ci]] = str(i)
        worst = max(worst, d)
    text = []
    for head, cols, rows in fr:
        for r in rows:
            r[ci] = new[r[ci]]
        rows.sort(key=lambda r: int(r[ci]))
        text += head + [" ".join(r) for r in rows]
    with open(dump + ".part", "w") as f:
        f.write("\n".join(text) + "\n")
    os.replace(dump + ".part", dump)
    bonds = os.path.join(port_dir, "bonds.tsv")
    with open(bonds) as f:
        lines = f.read().splitlines()
    lines = [ln if ln.startswith("#") else " ".join(new[w] for w in ln.split()) for ln in lines]
    with open(bonds, "w") as f:
        f.write("\n".join(lines) + f"\n# ids renumbered to hvi-dem's by step-0 position (l3.py)\n")
    return worst


def mean_se(x):
    n = len(x)
    m = sum(x) / n
    s = math.sqrt(sum((v - m) ** 2 for v in x) / (n - 1)) if n > 1 else 0.0
    return m, s / math.sqrt(n)


def main():
    members = int(sys.argv[1]) if len(sys.argv) > 1 else 8
    if members < 2:
        die("MEMBERS must be ≥ 2 (L3 compares ensembles)")
    work = os.path.join(ROOT, "target", "native-l3")
    hvi = os.path.join(ROOT, "target", "release", "hvi-dem")
    sh("cargo", "build", "--release", "--quiet")
    base_text = open(os.path.join(HERE, "impact.toml")).read()
    base = tomllib.loads(base_text)
    suite, port, hvid = (os.path.join(work, d) for d in ("suite", "port", "hvi"))
    shutil.rmtree(work, ignore_errors=True)
    for k in range(members):
        d = os.path.join(suite, CASE, f"member-{k}")
        os.makedirs(d)
        text = re.sub(r"(?m)^seed = \d+$", f"seed = {base['seed'] + k}", base_text)
        with open(os.path.join(d, "scene.toml"), "w") as f:
            f.write(text)
        sh(hvi, "deck", os.path.join(d, "scene.toml"), "--native", "--out", d)
        sh(hvi, "deck", os.path.join(d, "scene.toml"), "--out", os.path.join(hvid, f"member-{k}"))
    r, m = base["run"], base["material"]
    with open(os.path.join(suite, CASE, "case.toml"), "w") as f:
        f.write(f'name = "{CASE}"\n'
                f'description = "verification/native/impact.toml, native deck: LAMMPS builds the bodies and draws the thermal velocities"\n'
                f'dt = {r["dt"]}\nsteps = {r["steps"]}\nthermo_every = {r["thermo_every"]}\n'
                f'dump_every = {r["dump_every"]}\nmembers = {members}\nlevels = ["L3"]\nrule = "lammps"\n'
                f'[parameters]\nepsilon = 1.0\nsigma = 1.0\nmass = 1.0\nkappa = {m["kappa"]}\n'
                f'skin = {r["skin"]}\nr_cut = {base["breaking"]["r_cut"]}\n')
    with open(os.path.join(suite, "suite.toml"), "w") as f:
        f.write(f'format = 1\nquick = false\ncases = ["{CASE}"]\n')

    t0 = time.time()
    sh(os.path.join(ROOT, "verification", "conformance", "run-lammps.sh"), suite, port)
    t_lammps = time.time() - t0
    worst = max(relabel(k, os.path.join(port, CASE, f"member-{k}"),
                        os.path.join(hvid, f"member-{k}", "data.lammps")) for k in range(members))
    t0 = time.time()
    check = subprocess.run([hvi, "conformance", "check", suite, port, "--runs", "1"],
                           capture_output=True, text=True)
    t_check = time.time() - t0
    if check.returncode not in (0, 1):
        die(f"conformance check failed: {check.stderr.strip()}")

    rows = [ln.split("\t") for ln in open(os.path.join(port, "conformance.tsv")).read().splitlines()]
    l3 = next(r for r in rows[1:] if r[1] == "L3")
    tests = [ln.split("\t") for ln in open(os.path.join(port, "conformance-l3.tsv")).read().splitlines()]
    cache = json.load(open(os.path.join(suite, CASE, "reference-l3.json")))
    ref = {}
    for o in cache["observables"]:
        for name, v in o["values"]:
            ref.setdefault(name, []).append(v)
    steps, every = r["steps"], r["thermo_every"]
    mid = (steps // 2) // every * every
    ours = {}
    for k in range(members):
        e = open(os.path.join(port, CASE, f"member-{k}", "energies.tsv")).read().splitlines()
        head = e[0].split("\t")
        table = {int(ln.split("\t")[0]): ln.split("\t") for ln in e[1:]}
        for at, tag in ((mid, "mid"), (steps, "end")):
            for col in ("breaks", "kinetic", "contact", "bond"):
                ours.setdefault(f"{col}@{tag}", []).append(float(table[at][head.index(col)]))

    n_atoms = sum(1 for _ in data_atoms(os.path.join(hvid, "member-0", "data.lammps")))
    out = [
        "# Native deck: L3 against hvi-dem's ensemble",
        "",
        f"Generated by `python3 verification/native/l3.py {members}` "
        f"({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}).",
        "",
        f"Scene verification/native/impact.toml: {n_atoms} particles, {steps} steps of dt = {r['dt']}. "
        f"{members} LAMMPS runs of the native deck (seeds {base['seed']}..{base['seed'] + members - 1}, "
        f"serial, two at a time: {t_lammps:.0f} s) against {members} hvi-dem runs "
        f"(the check, with its reference ensemble: {t_check:.0f} s).",
        f"Step-0 positions of every LAMMPS atom matched hvi-dem's to {worst:.2e} σ at worst (ids renumbered by that match).",
        "",
        f"**L3: {l3[2]}** — {l3[4]}",
        "",
        "| observable | test | p | rejected (Holm) |",
        "|---|---|---|---|",
    ]
    for t in tests[1:]:
        out.append(f"| {t[1]} | {t[2]} | {float(t[3]):.3g} | {t[4]} |")
    out += ["", "Energy observables, mean ± standard error over the members:", "",
            f"| observable | LAMMPS native deck (N = {members}) | hvi-dem (N = {members}) |", "|---|---|---|"]
    for name in ours:
        a, b = mean_se(ours[name]), mean_se(ref[name])
        out.append(f"| {name} | {a[0]:.6g} ± {a[1]:.2g} | {b[0]:.6g} ± {b[1]:.2g} |")
    with open(os.path.join(HERE, "results.md"), "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"l3.py: L3 {l3[2]}; wrote {os.path.join(HERE, 'results.md')}")


if __name__ == "__main__":
    main()
