#!/usr/bin/env bash
# Annotates one long drive in independent shards with GNU parallel (Debian's
# `parallel`): each shard is `digihead-cli annotate --range A:B` into the same
# output folder. A frame's mask depends only on its class and the grids, so
# the shards need no coordination and their union is byte-identical to one
# run (tests/core/pgrid/cli_annotate_shards_test.cpp checks it).
#
# Usage: scripts/annotate_parallel.sh DRIVE GRIDS.pgrids OUT [SHARD_FRAMES] [JOBS]
#   GRIDS.pgrids from `digihead-cli build-grids`; SHARD_FRAMES per shard
#   (default 10000); JOBS at once (default: one per core, each single-threaded).
# Env: DIGIHEAD_CLI (default build/app/digihead-cli); extra annotate options in
#   ANNOTATE_ARGS (e.g. "--threshold 0.98 --cell 5"; "--overwrite" to rerun into
#   an OUT that already holds an earlier run's files, which annotate refuses).
set -euo pipefail
DRIVE=$1 GRIDS=$2 OUT=$3 SHARD=${4:-10000} JOBS=${5:-$(nproc)}
CLI="${DIGIHEAD_CLI:-$(dirname "$0")/../build/app/digihead-cli}"
command -v parallel >/dev/null || { echo "GNU parallel is missing: apt-get install parallel" >&2; exit 2; }
INFO=$("$CLI" info "$DRIVE" --json)
FIRST=$(sed -n 's/^ *"first_frame": *\([0-9-]*\).*/\1/p' <<< "$INFO")
LAST=$(sed -n 's/^ *"last_frame": *\([0-9-]*\).*/\1/p' <<< "$INFO")
[ -n "$FIRST" ] && [ -n "$LAST" ] || { echo "cannot read the frame range of $DRIVE" >&2; exit 1; }
mkdir -p "$OUT"
read -r -a EXTRA <<< "${ANNOTATE_ARGS:-}"
for ((a = FIRST; a <= LAST; a += SHARD)); do echo "$a:$((a + SHARD))"; done |
  parallel --halt now,fail=1 -j "$JOBS" \
    "$CLI" annotate "$DRIVE" --pgrids "$GRIDS" --range {} --workers 1 --quiet "${EXTRA[@]}" --out "$OUT"
