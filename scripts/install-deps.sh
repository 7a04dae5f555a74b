#!/usr/bin/env bash
# Install the Debian packages titop needs, and only those that are missing.
# Used by scripts/run_main.sh, scripts/run_tests.sh and .ci/run.
# Why each package is there: docs/dependencies.md.
set -euo pipefail

packages=(
  build-essential cmake pkg-config     # C11 compiler, build system
  libopenblas-dev liblapacke-dev       # BLAS/LAPACK (OpenBLAS) and LAPACK's C interface
  libmatio-dev                         # MAT-file v5 export (MATLAB, Octave, scipy)
  libcjson-dev                         # the JSON spacecraft spec
  libsuitesparse-dev libarpack2-dev    # sparse FEM: CHOLMOD factorisations, ARPACK eigenvalues
  libsundials-dev                      # the simulator's variable-step integrator (CVODE)
  libcmocka-dev                        # unit-test framework
  python3 python3-numpy python3-scipy  # /usr/bin/python3 + numpy/scipy: interop oracles and clients
  python3-pytest python3-matplotlib    # binding tests, singular-value plots
  python3-jsonschema                   # a third-party validator of the spec's JSON Schema (tests)
  octave octave-control                # a real client of the exports (interop tests)
  chromium                             # a real browser: headless screenshot of the mission report (tests)
  libopenmpi-dev openmpi-bin           # MPI: `mpirun titop campaign` (the optional TITOP_MPI engine, on in CI)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo_cmd=(sudo); else
    echo "install-deps: missing packages ${missing[*]} and not root (no sudo)" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${missing[*]}" >&2
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
