#!/usr/bin/env bash
# Installs the Debian packages, builds reactdem with warnings as errors and runs every test that is
# not labelled slow (unit, physics, regression, input errors). Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset ci > /dev/null
cmake --build build-ci -j"$(nproc)"
ctest --test-dir build-ci --output-on-failure -j"$(nproc)" -LE slow "$@"
