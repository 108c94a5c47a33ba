#!/usr/bin/env bash
# Slurm job array: annotates one long drive in shards, one array task per
# SHARD_FRAMES frames, all into the same output folder (the shards need no
# coordination: a frame's mask depends only on its class and the grids).
#
#   sbatch --array=0-$(( (LAST_FRAME + SHARD_FRAMES) / SHARD_FRAMES - 1 )) \
#          --export=ALL,DRIVE=/data/drive1,GRIDS=/data/city.pgrids,OUT=/data/drive1-auto \
#          scripts/annotate_slurm.sbatch
#
# Env: DRIVE, GRIDS, OUT (required); SHARD_FRAMES (default 10000); FIRST_FRAME
# (default 0); DIGIHEAD_CLI (default digihead-cli on PATH); ANNOTATE_ARGS
# (add --overwrite to rerun tasks whose shards already wrote files: annotate
# refuses to replace them otherwise).
#SBATCH --job-name=digihead-annotate
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=01:00:00
set -euo pipefail
: "${DRIVE:?} ${GRIDS:?} ${OUT:?}"
SHARD=${SHARD_FRAMES:-10000}
A=$(( ${FIRST_FRAME:-0} + SLURM_ARRAY_TASK_ID * SHARD ))
read -r -a EXTRA <<< "${ANNOTATE_ARGS:-}"
mkdir -p "$OUT"
exec "${DIGIHEAD_CLI:-digihead-cli}" annotate "$DRIVE" --pgrids "$GRIDS" --range "$A:$((A + SHARD))" \
  --workers "${SLURM_CPUS_PER_TASK:-0}" --quiet "${EXTRA[@]}" --out "$OUT"
