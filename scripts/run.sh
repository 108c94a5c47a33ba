#!/usr/bin/env bash
# The README's run command: set up, build, and run the main job on a bundled
# sample drive.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh dev
./build/app/digihead-cli info sample_drives/city
