#!/usr/bin/env bash
# Installs the Debian packages, builds reactdem (Release) and runs the embedded default scenario.
# Results go to ./out (summary.json, run.h5, run.xdmf, histories/*.csv, compression.png).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release > /dev/null
cmake --build build -j"$(nproc)" --target reactdem
./build/src/app/reactdem run --out out "$@"
