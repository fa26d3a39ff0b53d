#!/usr/bin/env bash
# A `mottrack tune` search as a Slurm job array: one shard per array task, then a merge job
# that runs when every shard has finished.
#
#   bash scripts/slurm/tune-array.sh            # submits the array and the merge job
#   DRY_RUN=1 bash scripts/slurm/tune-array.sh  # prints the sbatch commands only
#
# Edit the settings below (or set them in the environment). Each array task runs
#   mottrack tune ... --shard I/SHARDS --journal OUT/shards/journal-I.jsonl --out OUT/shards/I
# and the merge job runs
#   mottrack tune merge OUT/shards/journal-*.jsonl --out OUT
# which writes the leaderboard (OUT/leaderboard.txt), OUT/best.toml (several objectives:
# OUT/front/) and OUT/trials.csv. A failed or pre-empted task can simply be resubmitted
# (sbatch --array=I ...): its journal makes it resume where it stopped.
#
# Grid and random: trial k runs in shard k mod SHARDS, and the merged result equals one
# unsharded run. TPE: shard I runs its own seeded stream (seed + I) of TRIALS / SHARDS trials.

# ---- settings -------------------------------------------------------------------------------
SHARDS=${SHARDS:-8}                                   # array tasks
SPACE=${SPACE:-configs/tune/dice-memory.toml}         # search space
MOT_DIR=${MOT_DIR:-MOT17/train}                       # split folder (seqinfo.ini, gt/gt.txt)
DETECTIONS=${DETECTIONS:-deep_sort_dets/MOT17_train}  # <SEQ>.npy files
SEQS=${SEQS:-"MOT17-05-FRCNN MOT17-09-FRCNN MOT17-09-SDP"}  # tuning sequences
OBJECTIVE=${OBJECTIVE:-HOTA}
SAMPLER=${SAMPLER:-random}                            # grid, random or tpe
TRIALS=${TRIALS:-400}                                 # the whole search (all shards)
SEED=${SEED:-0}
OUT=${OUT:-tune-slurm}                                # results folder (on a shared file system)
MOTTRACK=${MOTTRACK:-mottrack}                        # the binary (e.g. target/release/mottrack)
CPUS=${CPUS:-4}                                       # cores per task
TIME=${TIME:-01:00:00}                                # time limit per task
SBATCH_EXTRA=${SBATCH_EXTRA:-}                        # e.g. "--partition=cpu --account=myproj"
# ----------------------------------------------------------------------------------------------
set -euo pipefail

seq_args=()
for s in $SEQS; do seq_args+=(--seq "$s"); done

case "${1:-submit}" in
  shard)
    # Inside an array task (or by hand: bash tune-array.sh shard I).
    I=${2:-${SLURM_ARRAY_TASK_ID:?not inside an array task; pass the shard index}}
    mkdir -p "$OUT/shards"
    exec "$MOTTRACK" tune --space "$SPACE" --mot-dir "$MOT_DIR" --detections "$DETECTIONS" "${seq_args[@]}" \
      --objective "$OBJECTIVE" --sampler "$SAMPLER" --trials "$TRIALS" --seed "$SEED" \
      --shard "$I/$SHARDS" --journal "$OUT/shards/journal-$I.jsonl" --out "$OUT/shards/$I" \
      --threads "${SLURM_CPUS_PER_TASK:-$CPUS}" --quiet
    ;;
  merge)
    journals=()
    for ((i = 0; i < SHARDS; i++)); do journals+=("$OUT/shards/journal-$i.jsonl"); done
    "$MOTTRACK" tune merge "${journals[@]}" --out "$OUT" | tee "$OUT/leaderboard.txt"
    ;;
  submit)
    script=$(readlink -f "$0")
    run() { if [ -n "${DRY_RUN:-}" ]; then echo "$*" >&2; echo 1; else "$@"; fi; }
    mkdir -p "$OUT/logs"
    # shellcheck disable=SC2086
    array=$(run sbatch --parsable --job-name=mottrack-tune --array="0-$((SHARDS - 1))" --cpus-per-task="$CPUS" \
      --time="$TIME" --output="$OUT/logs/shard-%a.out" $SBATCH_EXTRA --export=ALL "$script" shard)
    array=${array%%;*}
    # shellcheck disable=SC2086
    merge=$(run sbatch --parsable --job-name=mottrack-tune-merge --dependency="afterok:$array" --cpus-per-task=1 \
      --time=00:10:00 --output="$OUT/logs/merge.out" $SBATCH_EXTRA --export=ALL "$script" merge)
    echo "submitted array job $array ($SHARDS shards) and merge job ${merge%%;*}; results in $OUT/" >&2
    ;;
  *)
    echo "usage: $0 [submit|shard I|merge]" >&2
    exit 2
    ;;
esac
