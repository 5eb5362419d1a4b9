#!/usr/bin/env python3
"""The cost exponent over several benchmark runs: mean ± standard error of each estimator.

Reads the `results.md` files that bench.py wrote (equal-length measurements) and prints, for
each of its three estimators of the cost exponent, every run's value and their mean ± the
standard error of the mean (N = the number of files).

    python3 verification/bench/spread.py verification/bench/results-equal-length-2100.md verification/bench/results-equal-length-2126.md verification/bench/results.md

It writes target/bench/spread.md.
"""

import re
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PATTERN = re.compile(
    r"cost exponent, (\d+)–(\d+) particles: ([0-9.]+) from the chained median ratios of\s+"
    r"adjacent measurements; ([0-9.]+) fitted .*? to the median\s+measurement of each size, ([0-9.]+) to the fastest",
    re.S,
)
ESTIMATORS = ["chained median ratios", "fit to the median measurements", "fit to the fastest measurements"]


def main():
    files = sys.argv[1:]
    if len(files) < 2:
        sys.exit("spread: give at least two results files written by bench.py")
    runs = []
    for f in files:
        m = PATTERN.search(Path(f).read_text())
        if not m:
            sys.exit(f"spread: {f} has no cost exponent from equal-length measurements (bench.py's results.md)")
        runs.append((f, int(m.group(1)), int(m.group(2)), [float(x) for x in m.groups()[2:]]))
    lines = [f"## Cost exponent {runs[0][1]}–{runs[0][2]} particles over {len(runs)} benchmark runs", ""]
    lines.append("| estimator | " + " | ".join(Path(f).name for f, *_ in runs) + " | mean ± standard error |")
    lines.append("|---|" + "---|" * len(runs) + "---|")
    for k, name in enumerate(ESTIMATORS):
        values = [r[3][k] for r in runs]
        se = statistics.stdev(values) / len(values) ** 0.5
        lines.append(f"| {name} | " + " | ".join(f"{v:.3f}" for v in values) + f" | {statistics.mean(values):.3f} ± {se:.3f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    out = ROOT / "target/bench/spread.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(f"written {out}")


if __name__ == "__main__":
    main()
