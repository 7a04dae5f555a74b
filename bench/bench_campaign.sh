#!/usr/bin/env bash
# bench_campaign.sh -- the campaign engines side by side (issue 10; bench/README.md "Campaigns").
#   bench/bench_campaign.sh [BUILD_DIR] [N] [SPEC SCENARIO]
# Runs the same N-run campaign (default: the rigid test mission, N = 40) in process (-j 1, the
# baseline), on 2 forked workers (-j 2), and under mpirun with 2 ranks (1 worker: the MPI path's
# per-run overhead against the in-process run) and 3 ranks (2 workers, the master oversubscribed),
# checks every table equals the baseline's, and prints wall times, the parallel efficiency
# T_1 / (W T_W) and the master's CPU per recorded run (the per-message cost of docs/cluster.md's
# throughput model). Not a test: timings depend on the machine's load.
set -euo pipefail
build=${1:-build}
n=${2:-40}
root=$(cd "$(dirname "$0")/.." && pwd)
spec=${3:-$root/tests/mission/rigid.json}
scen=${4:-$root/tests/mission/scenario_rigid.json}
titop=$build/titop
export OPENBLAS_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# run NAME OPTS CMD...: wall time of one campaign (s) and the master's CPU per run (ms) into $tmp/NAME.t
run() {
  local name=$1 opts=$2
  shift 2
  local t0 t1 ms
  t0=$(date +%s.%N)
  # shellcheck disable=SC2086  # opts: the engine's words
  "$@" campaign "$spec" --scenario "$scen" -n "$n" --seed 1 -o "$tmp/$name" --no-report $opts 2>"$tmp/$name.err" >/dev/null
  t1=$(date +%s.%N)
  ms=$(sed -n 's/.*spent \([0-9.e+-]*\) ms of CPU per run.*/\1/p' "$tmp/$name.err")
  echo "$t0 $t1 ${ms:-nan}" >"$tmp/$name.t"
  if [ "$name" != serial ]; then cmp -s "$tmp/serial/results.csv" "$tmp/$name/results.csv" ||
    { echo "bench_campaign: $name's table differs from the serial one" >&2; exit 1; }; fi
}

run serial "-j 1" "$titop"
run forked2 "-j 2" "$titop"
if command -v mpirun >/dev/null && ldd "$titop" | grep -q libmpi; then
  run mpi2 "" mpirun -np 2 --oversubscribe "$titop"
  run mpi3 "" mpirun -np 3 --oversubscribe "$titop"
fi

echo "# titop campaign engines: $n runs of $(basename "$spec") / $(basename "$scen"), $(nproc) cores"
for e in serial:1 forked2:2 mpi2:1 mpi3:2; do
  name=${e%%:*}
  [ -f "$tmp/$name.t" ] && echo "$name ${e##*:} $(cat "$tmp/$name.t")"
done | awk -v n="$n" '
  { label = $1 == "serial" ? "in process (-j 1)" : $1 == "forked2" ? "forked (-j 2)" : $1 == "mpi2" ? "mpirun -np 2" : "mpirun -np 3"
    wall = $4 - $3; if (NR == 1) { t1 = wall; printf "%-20s %8s %9s %12s %11s %16s\n", "engine", "workers", "wall [s]", "per run [s]", "efficiency", "master [ms/run]" }
    printf "%-20s %8d %9.2f %12.4f %11.2f %16s\n", label, $2, wall, wall / n, t1 / ($2 * wall), $5
    if ($1 == "mpi2") printf "MPI path overhead per run (np 2, one worker, against in process): %.1f ms\n", 1000 * (wall - t1) / n }'
