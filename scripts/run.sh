#!/usr/bin/env bash
# The README's run command: set up, build, and run the product's main job on
# the bundled sample drives — build Probability Grids from a drive's hand
# annotations, auto-annotate the whole drive (0/1/2 masks in
# out/city/regions, the drive format's region masks, with confidence maps and
# overlay previews beside them), and print the evaluation in the layout of
# thesis Figure 55; then the grids beside the appearance classifier on the
# harder suburb drive, where the grids are no longer 100 %.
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
echo
echo "== The harder suburb drive (shadows, patched road, parked cars, pedestrians): the grids and the"
echo "== appearance classifier at equal completeness, trained on 20 % of the frames, scored on the rest"
"$CLI" evaluate-appearance --train "$D/suburb" --test "$D/suburb" --protocol honest --masks truth --gold truth \
    --subsample 0.2 --repeats 1 --grid-mode single,shrink --completeness 0.4,0.5,0.6,0.7,0.8,0.9,1
