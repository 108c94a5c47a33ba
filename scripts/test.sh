#!/usr/bin/env bash
# The README's test command: set up, build, and run every test (core and
# headless widget tests) with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh ci
ctest --preset ci -j "$(nproc)"
