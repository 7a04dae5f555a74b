#!/usr/bin/env bash
# The whole test suite on a fresh Debian machine: install what is missing,
# then build and run every test twice -- a normal -Werror build and an
# AddressSanitizer + UndefinedBehaviorSanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
export OPENBLAS_NUM_THREADS=1   # bit-identical reruns; tests are small

echo "== normal build (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTITOP_WERROR=ON -DTITOP_MPI=ON >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" -LE long   # long: ctest -L long (scripts/run_campaign.sh)

echo "== ASan + UBSan build (build-asan/)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DTITOP_SANITIZE=ON -DTITOP_WERROR=ON -DTITOP_BUILD_BENCH=OFF -DTITOP_MPI=ON >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE long
echo "== all tests passed (normal and sanitized)"
