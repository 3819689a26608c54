#!/usr/bin/env bash
# gearsph against LAMMPS MACHDYN (smd/tlsph + smd/hertz) on the two peer problems of scripts/peers/, measured in
# the same minutes on this machine: the codes alternate, REPEATS times each, and the table keeps every run (take
# the best of each column: on a shared machine the slow runs measure the other jobs).
#
#   scripts/peer-bench.sh [SCRATCH] [GEARSPH]
#
# SCRATCH (default /tmp/gearsph-peers) receives a virtual environment with the LAMMPS wheel (it carries MACHDYN)
# and the mpich wheel (libmpi), and the LAMMPS logs. GEARSPH defaults to target/peer/gearsph (build it with
# `cargo build --profile peer -p gearsph`: fat LTO, one codegen unit). LAMMPS runs on RANKS MPI ranks with one thread each (it has no OpenMP variant of
# these pair styles), gearsph on as many threads (`--threads`). Environment: REPEATS (3), RANKS (2).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
scratch="${1:-/tmp/gearsph-peers}"
gearsph="${2:-$here/../target/peer/gearsph}"
repeats="${REPEATS:-3}"
ranks="${RANKS:-2}"
mkdir -p "$scratch"
scratch="$(cd "$scratch" && pwd)"

if [ ! -x "$scratch/venv_lammps/bin/lmp" ]; then
  python3 -m venv "$scratch/venv_lammps"
  "$scratch/venv_lammps/bin/pip" install --quiet lammps==2025.7.22.4.0 mpich
fi
export PATH="$scratch/venv_lammps/bin:$PATH"

# The LAMMPS inputs and variables of scripts/peers/README.md.
rings_vars=(-var nsteps 400 -var E 1.0e7 -var nu 0.3975 -var rho 1.0 -var R 0.04 -var Rin 0.03 -var l0 5.0e-4
  -var hfac 3.01 -var v 237.94 -var gap 24 -var dt 1.0e-8)
discs_vars=(-var nsteps 2000)

# Particle-steps per second of a LAMMPS log: "Loop time of T on P procs for S steps with N atoms".
lammps_rate() {
  awk '/^Loop time of/ { printf "%.3e\n", $12 * $9 / $4 }' "$1"
}

lammps() { # problem input vars...
  local problem="$1" input="$2"
  shift 2
  local log="$scratch/$problem.$$.log"
  (cd "$here/peers" && OMP_NUM_THREADS=1 mpirun -np "$ranks" lmp -in "$input" "$@" -log "$log" -screen none >/dev/null)
  lammps_rate "$log"
}

gearsph_rate() { # case
  "$gearsph" bench --case "$1" --threads "$ranks" | awk '{ for (i = 1; i < NF; i++) if ($(i + 1) == "particle-steps/s") print $i }'
}

printf '| problem | run | gearsph particle-steps/s | LAMMPS particle-steps/s | ratio |\n|---|---|---|---|---|\n'
for problem in rings discs3d; do
  for k in $(seq "$repeats"); do
    g="$(gearsph_rate "$problem")"
    if [ "$problem" = rings ]; then
      l="$(lammps rings in.smd_discs "${rings_vars[@]}")"
    else
      l="$(lammps discs3d in.smd_3d "${discs_vars[@]}")"
    fi
    printf '| %s | %d | %s | %s | %.1f |\n' "$problem" "$k" "$g" "$l" "$(awk -v g="$g" -v l="$l" 'BEGIN { print g / l }')"
  done
done
