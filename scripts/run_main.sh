#!/usr/bin/env bash
# The main job on a fresh Debian machine: install what is missing, build, and run the SPCM
# benchmark end to end: read data/spcm.json, assemble the free-floating uncertain model, reduce
# it, export it (build/spcm.mat and the CSV files in build/spcm_csv) and print its summary; then
# fly the benchmark's timeline (data/scenario.json: slew, coarse and fine pointing) on the
# nonlinear simulator with the baseline controllers, judge the ESA pointing requirements and
# write the report (build/mission/index.html, report.md, PNG plots, results.json), with the
# controllers' disk margins on the LFT at the nominal and 20 sampled spacecraft.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$jobs" --target titop_cli
mkdir -p build/spcm_csv
./build/titop build data/spcm.json -o build/spcm.mat --csv build/spcm_csv
# EXPRK4 at 5 ms: the stiff isolator and structural modes integrated exactly (docs/simulator.md (S7b))
OPENBLAS_NUM_THREADS=1 ./build/titop mission data/spcm.json --scenario data/scenario.json \
  --method exprk4 --step 0.005 -o build/mission
