#!/usr/bin/env bash
# LAMMPS as a port of a conformance suite: runs every case (member) of suite DIR and writes
# what `hvi-dem conformance check DIR PORTDIR` reads (docs/ports.md):
#
#   verification/conformance/run-lammps.sh DIR PORTDIR [-- LAUNCHER ARGS | -- LMP-ARGS]
#
#   ... DIR PORTDIR                           serial, two runs at a time (2 cores)
#   ... DIR PORTDIR -- mpirun -np 2           each run on 2 MPI ranks (the venv's mpirun)
#   ... DIR PORTDIR -- -sf omp -pk omp 2      each run with 2 OpenMP threads
#
# Words after `--` that start with `-` are extra lmp arguments; otherwise they are a
# launcher command put in front of lmp. Runs go one at a time unless the port is serial.
# Per run folder PORTDIR/CASE[/member-K]: in.lammps (the suite's deck plus the thermo
# keywords, dump and bond dump the port files need, see lammps_port.py), data.lammps,
# log.lammps, dump.lammpstrj, energies.tsv, bonds.tsv.
#
# LAMMPS: $HVI_DEM_LMP, else target/lammps-venv/bin/lmp (the PyPI wheel: `python3 -m venv
# target/lammps-venv && target/lammps-venv/bin/pip install lammps mpich`); its lib/ goes on
# LD_LIBRARY_PATH (the wheel's liblammps needs mpich's libmpi.so.12 there).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
die() { echo "run-lammps.sh: $*" >&2; exit 2; }

[[ $# -ge 2 ]] || die "usage: run-lammps.sh DIR PORTDIR [-- launcher args | -- lmp args]"
suite=$1 port=$2
shift 2
launcher=() lmpargs=()
if [[ $# -gt 0 ]]; then
  [[ $1 == -- ]] || die "unexpected '$1'; launcher or lmp arguments go after '--'"
  shift
  if [[ $# -gt 0 && $1 == -* ]]; then lmpargs=("$@"); else launcher=("$@"); fi
fi
[[ -f $suite/suite.toml ]] || die "$suite/suite.toml: missing; write a suite with \`hvi-dem conformance write $suite\`"

lmp=${HVI_DEM_LMP:-$PWD/target/lammps-venv/bin/lmp}
[[ -x $lmp ]] || die "LAMMPS not found at $lmp: set HVI_DEM_LMP to an lmp binary, or install it with \`python3 -m venv target/lammps-venv && target/lammps-venv/bin/pip install lammps mpich\`"
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
bin=$(dirname "$lmp")
export LD_LIBRARY_PATH="$(dirname "$bin")/lib:${LD_LIBRARY_PATH:-}"
export PATH="$bin:$PATH"           # `mpirun`/`mpiexec` of the same venv as lmp
export HYDRA_LAUNCHER=fork         # mpich on one machine, no ssh
# Idle OpenMP threads sleep instead of spinning: on 2 shared cores a spinning thread holds
# the core its partner needs (bonded-pair, -pk omp 2, loaded machine: 2.2 s passive, 14.7 s
# active). The wait policy does not change the arithmetic.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
styles=$("$lmp" -h 2>&1) || die "$lmp does not start (lmp -h failed: $(echo "$styles" | tail -n 1))"
for style in bond/break lepton property/local; do
  grep -qw -- "$style" <<<"$styles" || die "$lmp lacks the style $style (needs the MC, LEPTON packages); install the PyPI wheel"
done
if [[ ${#launcher[@]} -gt 0 ]]; then
  command -v "${launcher[0]}" > /dev/null || die "launcher '${launcher[0]}' not found (looked in $bin and PATH)"
fi

mapfile -t runs < <(python3 "$here/lammps_port.py" runs "$suite") || exit 2
mkdir -p "$port"

one() {  # one run folder: prepare, run, convert; a failed run keeps its log, not its port files
  local run=$1 out=$port/$1
  rm -rf "$out"
  python3 "$here/lammps_port.py" prepare "$suite" "$run" "$out" || return 2
  if ! (cd "$out" && "${launcher[@]}" "$lmp" "${lmpargs[@]}" -in in.lammps -log log.lammps -screen none > lmp.out 2>&1); then
    echo "run-lammps.sh: LAMMPS failed in $out; last lines of its log:" >&2
    tail -n 5 "$out/log.lammps" "$out/lmp.out" 2>/dev/null | sed 's/^/    /' >&2
    rm -f "$out/dump.lammpstrj"
    return 1
  fi
  python3 "$here/lammps_port.py" convert "$suite" "$run" "$out" ||
    { rm -f "$out/dump.lammpstrj" "$out/energies.tsv" "$out/bonds.tsv"; return 2; }
  rm -f "$out/lmp.out"
}

start=$SECONDS
if [[ ${#launcher[@]} -eq 0 && ${#lmpargs[@]} -eq 0 ]]; then
  # serial lmp: two runs at a time on the 2 cores
  pids=() failed=0
  for run in "${runs[@]}"; do
    one "$run" &
    pids+=($!)
    if [[ ${#pids[@]} -ge 2 ]]; then
      wait "${pids[0]}" || failed=1
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
  [[ $failed -eq 0 ]] || { echo "run-lammps.sh: some runs failed (see above); $port is incomplete" >&2; exit 1; }
else
  for run in "${runs[@]}"; do
    one "$run" || { echo "run-lammps.sh: stopped; $port is incomplete" >&2; exit 1; }
  done
fi
{
  echo "LAMMPS port: $lmp ${lmpargs[*]}${launcher:+ via ${launcher[*]}}"
  "$lmp" -h 2>/dev/null | grep -m1 -i "^Large-scale\|LAMMPS (" || true
} > "$port/port.txt"
echo "run-lammps.sh: ${#runs[@]} runs of $suite in $port ($((SECONDS - start)) s)"
