#!/usr/bin/env bash
# Regenerates table.tsv and work-precision.png: builds hvi-dem, installs matplotlib into
# target/plotenv on first use, and runs the sweep (LAMMPS from $LAMMPS_VENV,
# or target/lammps-venv, which `cargo test --release` creates).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
if [ ! -x target/plotenv/bin/python ]; then
    python3 -m venv target/plotenv
    target/plotenv/bin/pip install --quiet matplotlib
fi
exec target/plotenv/bin/python verification/work-precision/work_precision.py
