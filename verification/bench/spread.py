#!/usr/bin/env python3
"""The cost exponent over several benchmark runs: mean ± standard error of each estimator.

Reads the `results.md` files that bench.py wrote (equal-length measurements) and prints, for
each of its three estimators of the cost exponent, every run's value and their mean ± the
standard error of the mean (N = the number of files). Where two or more of the files have
the per-stage table, also each stage's exponent and the ns per particle-step it adds from
the smallest size to the largest, mean ± standard error over those files.

    python3 verification/bench/spread.py verification/bench/results-equal-length-2100.md verification/bench/results-equal-length-2126.md verification/bench/results.md

It writes target/bench/spread.md.
"""

import math
import re
import statistics
import sys
from pathlib import Path

from bench import STAGES  # the stages of bench.py's tables, in their order

ROOT = Path(__file__).resolve().parents[2]
PATTERN = re.compile(
    r"cost exponent, (\d+)–(\d+) particles: ([0-9.]+) from the chained median ratios of\s+"
    r"adjacent measurements; ([0-9.]+) fitted .*? to the median\s+measurement of each size, ([0-9.]+) to the fastest",
    re.S,
)
ESTIMATORS = ["chained median ratios", "fit to the median measurements", "fit to the fastest measurements"]
# bench.py's "Where the cost grows" table: a row per size, ns per particle-step by stage.
STAGE_TABLE = re.compile(r"## Where the cost grows.*?\n((?:\| \d+ \|[^\n]*\n)+)", re.S)


def mean_se(values, digits=3):
    """`mean ± standard error` of `values` (N ≥ 2), to `digits` decimals."""
    return f"{statistics.mean(values):.{digits}f} ± {statistics.stdev(values) / len(values) ** 0.5:.{digits}f}"


def main():
    files = sys.argv[1:]
    if len(files) < 2:
        sys.exit("spread: give at least two results files written by bench.py")
    runs = []
    for f in files:
        try:
            text = Path(f).read_text()
        except (OSError, UnicodeDecodeError) as e:
            sys.exit(f"spread: cannot read {f} ({e}); give results files written by bench.py")
        m = PATTERN.search(text)
        if not m:
            sys.exit(f"spread: {f} has no cost exponent from equal-length measurements (bench.py's results.md)")
        runs.append((f, int(m.group(1)), int(m.group(2)), [float(x) for x in m.groups()[2:]], STAGE_TABLE.search(text)))
    for f, lo, hi, *_ in runs[1:]:
        if (lo, hi) != runs[0][1:3]:
            sys.exit(f"spread: {f} covers {lo}–{hi} particles and {runs[0][0]} {runs[0][1]}–{runs[0][2]}; give runs over the same sizes")
    lines = [f"## Cost exponent {runs[0][1]}–{runs[0][2]} particles over {len(runs)} benchmark runs", ""]
    lines.append("| estimator | " + " | ".join(Path(f).name for f, *_ in runs) + " | mean ± standard error |")
    lines.append("|---|" + "---|" * len(runs) + "---|")
    for k, name in enumerate(ESTIMATORS):
        values = [r[3][k] for r in runs]
        lines.append(f"| {name} | " + " | ".join(f"{v:.3f}" for v in values) + f" | {mean_se(values)} |")
    staged = [(Path(f).name, m) for f, *_, m in runs if m]
    if len(staged) >= 2:
        # Per stage, from the smallest and the largest size of each run: its exponent and the
        # ns per particle-step it adds.
        row = lambda line: [float(c) for c in line.strip("|").split("|")[: len(STAGES) + 2]]
        ends = [(row(rows[0]), row(rows[-1])) for rows in (m.group(1).splitlines() for _, m in staged)]
        lines += ["", f"## Each stage over the {len(staged)} runs with a per-stage table ({', '.join(n for n, _ in staged)})", ""]
        lines.append("| | " + " | ".join(STAGES) + " | whole |")
        lines.append("|---|" + "---|" * (len(STAGES) + 1))
        cols = range(1, len(STAGES) + 2)
        exponent = lambda lo, hi, k: 1 + math.log(hi[k] / lo[k]) / math.log(hi[0] / lo[0])
        lines.append("| exponent, mean ± se | " + " | ".join(mean_se([exponent(lo, hi, k) for lo, hi in ends]) for k in cols) + " |")
        lines.append("| ns per particle-step added, mean ± se | " + " | ".join(mean_se([hi[k] - lo[k] for lo, hi in ends], 1) for k in cols) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    out = ROOT / "target/bench/spread.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(f"written {out}")


if __name__ == "__main__":
    main()
