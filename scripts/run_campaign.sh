#!/usr/bin/env bash
# The baseline's verification campaign (issue 9, "What must be shown" 3; docs/campaign.md): the SPCM
# default scenario on the nominal spacecraft and on 50 spacecraft drawn from the parameter
# distributions (seed 1), every requirement checked (tests/cli/test_cli_spcm_campaign.py, CTest
# label `long`). About an hour on two cores; run it again to resume where it stopped. Results in
# build/spcm_campaign (summary.md, index.html: the worst cases with their parameters).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
export OPENBLAS_NUM_THREADS=1
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)" --target titop_cli
ctest --test-dir build -L long --output-on-failure
