#!/usr/bin/env bash
# Regenerates verification/lammps/: for every canonical scene (plus a longer impact run
# that reaches the divergence horizon, and the default scene) it writes the deck, runs LAMMPS serially and for
# the envelope (2 MPI ranks; 2 OpenMP threads for chain3), runs hvi-dem, compares them
# with `hvi-dem compare`, and plots error against simulated time.
#
#   verification/lammps/report.sh
#
# LAMMPS: $HVI_DEM_LMP, else target/lammps-venv (installed as the cross-check test does).
# Plots: matplotlib in target/plotenv (installed on first use).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
work=target/verification-lammps
cargo build --release --quiet
hvi=$root/target/release/hvi-dem

if [[ -n "${HVI_DEM_LMP:-}" ]]; then
  lmp=$HVI_DEM_LMP
else
  venv=$root/target/lammps-venv
  if [[ ! -x $venv/bin/lmp ]]; then
    python3 -m venv "$venv" && "$venv/bin/pip" install --quiet lammps mpich
  fi
  lmp=$venv/bin/lmp
fi
bin=$(dirname "$lmp")
export LD_LIBRARY_PATH="$(dirname "$bin")/lib:${LD_LIBRARY_PATH:-}"
export HYDRA_LAUNCHER=fork
mpiexec=$bin/mpiexec
[[ -x $mpiexec ]] || mpiexec=mpiexec

plot=$root/target/plotenv
if [[ ! -x $plot/bin/python ]] || ! "$plot/bin/python" -c "import matplotlib" 2>/dev/null; then
  python3 -m venv "$plot" && "$plot/bin/pip" install --quiet matplotlib
fi

rm -rf "$work" && mkdir -p "$work"
scenes=(headon bonded-pair bond-break chain3 block6 impact impact-long default)
for s in "${scenes[@]}"; do
  d=$work/$s
  mkdir -p "$d"
  if [[ $s == impact-long ]]; then
    # the impact scene run 8000 steps (16 τ), dumped every 100
    sed -e 's/^name = "impact"/name = "impact-long"/' -e 's/^steps = 1000/steps = 8000/' \
        -e 's/^thermo_every = 50/thermo_every = 100/' -e 's/^dump_every = 50/dump_every = 100/' \
        lammps-inputs/impact/scene.toml > "$d/scene.toml"
  elif [[ $s == default ]]; then
    cp scenes/default.toml "$d/scene.toml"   # the embedded default scene, 16,736 particles
  else
    cp "lammps-inputs/$s/scene.toml" "$d/scene.toml"
  fi
  "$hvi" deck "$d/scene.toml" --out "$d/serial" > /dev/null
  cp -r "$d/serial" "$d/envelope"
  (cd "$d/serial" && "$lmp" -in in.lammps -log log.lammps -screen none)
  if [[ $s == chain3 ]]; then
    (cd "$d/envelope" && "$lmp" -sf omp -pk omp 2 -in in.lammps -log log.lammps -screen none)
    echo "serial vs 2 OpenMP threads" > "$d/envelope.kind"
  else
    (cd "$d/envelope" && "$mpiexec" -np 2 "$lmp" -in in.lammps -log log.lammps -screen none)
    echo "serial vs 2 MPI ranks" > "$d/envelope.kind"
  fi
  "$hvi" run "$d/scene.toml" --out "$d/hvi" > "$d/hvi.txt"
  "$hvi" compare "$d/hvi" "$d/serial" --envelope "$d/envelope" --out "$d/cmp" > "$d/compare.txt"
  tail -n 3 "$d/compare.txt" | head -n 2 | sed "s/^/$s: /"
done
"$plot/bin/python" verification/lammps/report.py "$work" verification/lammps "${scenes[@]}"
