#!/usr/bin/env bash
# Regenerate the validation report: sweeps, calibration, figures and README.md.
# Usage (from anywhere): verification/validation/run.sh
# Runs are kept under target/validation/ and resumed when rerun.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
cargo build --release --quiet
bin="$root/target/release/hvi-dem"
out="$root/target/validation"
mkdir -p "$out"
timed() { # name, command...
    local name=$1; shift
    local t0=$(date +%s.%N)
    "$@" > "$out/$name.log" 2> "$out/$name.err"
    echo "$name $(echo "$(date +%s.%N) - $t0" | bc)" >> "$out/wall.txt"
}
: > "$out/wall.txt"
timed default "$bin" run --out "$out/default" --force
# Scatter at fixed parameters: the default scene with three other thermal-velocity seeds.
for seed in 1 2 3; do
    sed "s/^seed = .*/seed = $seed/; s/^name = .*/name = \"seed$seed\"/" "$root/scenes/default.toml" > "$out/seed$seed.toml"
    timed seed$seed "$bin" run "$out/seed$seed.toml" --out "$out/seed$seed" --force
done
timed fig5 "$bin" sweep "$here/fig5.toml" --out "$out/fig5"
timed thin "$bin" sweep "$here/thin.toml" --out "$out/thin"
timed resolution "$bin" sweep "$here/resolution.toml" --out "$out/resolution"
timed calibrate "$bin" calibrate "$here/calibrate.toml" --out "$out/calibrate"
py="$root/target/plotenv/bin/python"
if [ ! -x "$py" ]; then
    python3 -m venv "$root/target/plotenv"
    "$root/target/plotenv/bin/pip" install --quiet matplotlib numpy
fi
"$py" "$here/report.py" "$out" "$here"
echo "report: $here/README.md"
