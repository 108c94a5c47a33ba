#!/usr/bin/env bash
# Regenerates the full-length synthetic drives (6,000 frames each, 640x480,
# ≈ 200 s at 30 fps) into sample_drives/full/<name> — git-ignored, never
# committed. Deterministic: the same command gives byte-identical drives.
# The short committed drives in sample_drives/<name> are the same recipes
# with fewer frames (see sample_drives/README.md).
#
# Usage: scripts/make_full_drives.sh [name …]     (default: the four of the figure tables;
#        suburb, the hard style for regions, only when named)
# Env:   DIGIHEAD_CLI  path of digihead-cli (default: build/app/digihead-cli)
#        FRAMES        frames per drive (default 6000)
set -euo pipefail
cd "$(dirname "$0")/.."
CLI="${DIGIHEAD_CLI:-build/app/digihead-cli}"
FRAMES="${FRAMES:-6000}"
OUT=sample_drives/full

recipe() {
  case "$1" in
    city)          echo "--style city --seed 11 --route-seed 101" ;;
    mountain_up)   echo "--style mountain --seed 21 --route-seed 202" ;;
    mountain_down) echo "--style mountain --seed 22 --route-seed 202 --reverse" ;;
    city_mount2)   echo "--style city --seed 12 --route-seed 103 --camera-lateral -0.35 --camera-yaw 4" ;;
    suburb)        echo "--style suburb --seed 1 --route-seed 11" ;;
    *) echo "unknown drive '$1'" >&2; exit 2 ;;
  esac
}

names=("$@")
[ ${#names[@]} -eq 0 ] && names=(city mountain_up mountain_down city_mount2)
mkdir -p "$OUT"
for n in "${names[@]}"; do
  rm -rf "$OUT/$n"
  # shellcheck disable=SC2046
  "$CLI" synth $(recipe "$n") --frames "$FRAMES" --size 640x480 --name "$n" --quiet --out "$OUT/$n"
done
