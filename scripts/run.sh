#!/usr/bin/env bash
# The README's run command: set up, build, and run the product's main job on
# the bundled sample drives — build Probability Grids from a drive's hand
# annotations, auto-annotate the whole drive (0/1/2 masks in
# out/city/regions, the drive format's region masks, with confidence maps and
# overlay previews beside them), and print the evaluation in the layout of
# thesis Figure 55.
#
# Env: OUT  output folder (default: out)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh dev
CLI=./build/app/digihead-cli
OUT="${OUT:-out}"
D=sample_drives

echo "== Auto-annotating every frame of city from its own hand-annotated frames"
# --overwrite: a rerun replaces this script's own earlier output in $OUT/city.
"$CLI" annotate "$D/city" --train "$D/city" --threshold 0.9 --confidence --overlay --overwrite --out "$OUT/city"

tests=(--test "$D/city:$D/city"
       --test "$D/mountain_up:$D/mountain_up"
       --test "$D/mountain_down:$D/mountain_down"
       --test "$D/mountain_up:$D/mountain_down"
       --test "$D/mountain_up:$D/city")
echo
echo "== Figure 55: accuracy (completeness), gold = the simulated hand annotations, as in the thesis"
"$CLI" evaluate-grids "${tests[@]}" --gold annotations
echo
echo "== The same against the exact truth masks"
"$CLI" evaluate-grids "${tests[@]}" --gold truth
