#!/usr/bin/env bash
# Soak test: 10^6 steps of a small impact (verification/soak/soak.toml, 433 particles),
# checkpointing every 50,000 steps. Passes when
#   - the ledger holds: max |E − E₀|/|E₀| ≤ 1e-3 (the accuracy bound's promise), and the
#     second half of the run drifts no further than the first (max error of the second
#     half ≤ 1.5 × that of the first, plus 1e-5);
#   - memory does not grow: peak resident size (VmHWM) once the run is 10% through is
#     within 5% + 1 MB of the peak at its end.
# Writes target/soak/report.txt; exits non-zero when a check fails.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
dir=target/soak
rm -rf "$dir"
mkdir -p "$dir"
scene=verification/soak/soak.toml
steps=$(awk -F' *= *' '$1=="steps"{print $2}' "$scene")
start=$(date +%s.%N)
target/release/hvi-dem run "$scene" --out "$dir/run" > "$dir/stdout" &
pid=$!
# Sample VmRSS and VmHWM (kB) with the share of the steps done, read from the newest
# checkpoint's name.
echo -e "seconds\tstep\tVmRSS_kB\tVmHWM_kB" > "$dir/memory.tsv"
while kill -0 "$pid" 2>/dev/null; do
    status=$(cat "/proc/$pid/status" 2>/dev/null || true)
    rss=$(awk '/^VmRSS/{print $2}' <<< "$status")
    hwm=$(awk '/^VmHWM/{print $2}' <<< "$status")
    ck=$(ls "$dir/run.partial/checkpoints" 2>/dev/null | tail -1 | tr -dc 0-9 || true)
    if [ -n "$rss" ]; then
        now=$(date +%s.%N)
        echo -e "$(echo "$now - $start" | bc)\t$((10#${ck:-0}))\t$rss\t$hwm" >> "$dir/memory.tsv"
    fi
    sleep 0.5
done
wait "$pid"
wall=$(echo "$(date +%s.%N) - $start" | bc)
python3 - "$dir" "$steps" "$wall" <<'PY'
import csv, sys
d, steps, wall = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
rows = list(csv.DictReader(open(f"{d}/run/thermo.tsv"), delimiter="\t"))
err = [(int(r["step"]), float(r["rel_error"])) for r in rows]
half = steps // 2
first = max(e for s, e in err if s <= half)
second = max(e for s, e in err if s > half)
final = err[-1][1]
total0, total1 = float(rows[0]["total"]), float(rows[-1]["total"])
mem = list(csv.DictReader(open(f"{d}/memory.tsv"), delimiter="\t"))
early = [m for m in mem if int(m["step"]) >= steps // 10]
hwm_early = int(early[0]["VmHWM_kB"]) if early else None
hwm_end = int(mem[-1]["VmHWM_kB"])
rss = [int(m["VmRSS_kB"]) for m in early]
ok_ledger = max(first, second) <= 1e-3 and second <= 1.5 * first + 1e-5
ok_mem = hwm_early is not None and hwm_end <= hwm_early * 1.05 + 1024
lines = [
    f"steps {steps}; {open(f'{d}/stdout').readline().split(': ', 1)[1].split(',')[0]}; wall {wall:.1f} s",
    f"ledger: E0 = {total0!r}, E_end = {total1!r}, final rel. error {final:.3e}",
    f"ledger: max rel. error first half {first:.3e}, second half {second:.3e} -> {'ok' if ok_ledger else 'FAIL'}",
    f"bonds broken {rows[-1]['breaks']}",
    f"memory: VmHWM at 10% of steps {hwm_early} kB, at end {hwm_end} kB; VmRSS after 10% min {min(rss) if rss else None} max {max(rss) if rss else None} kB ({len(mem)} samples) -> {'ok' if ok_mem else 'FAIL'}",
]
open(f"{d}/report.txt", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
sys.exit(0 if ok_ledger and ok_mem else 1)
PY
