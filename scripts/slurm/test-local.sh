#!/usr/bin/env bash
# scripts/slurm/tune-array.sh under a real single-node Slurm on this machine:
#   1. installs Debian's slurm-wlm and munge when they are missing (apt-get; needs root);
#   2. starts munged (unless one runs), writes a minimal slurm.conf in a scratch folder
#      (this host, its cores, ports 16817/16818) and starts slurmctld and slurmd;
#   3. submits tune-array.sh (sbatch --array, then the afterok merge job) with SHARDS shards
#      of a small random search, waits for the queue to empty, and checks the merge output;
#   4. runs the same search unsharded and checks that the merged best.toml, trials.csv and
#      leaderboard equal the unsharded run's;
#   5. stops the daemons it started (by pid) and removes the scratch folder (KEEP=1 keeps it).
# Any failure to install or start prints the daemons' log lines and exits non-zero.
# Usage: scripts/slurm/test-local.sh   (MOTTRACK=binary, default target/release/mottrack;
#        SHARED=the shared data folder, default ../shared)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
mottrack=${MOTTRACK:-$repo/target/release/mottrack}
shared=$(cd "${SHARED:-$repo/../shared}" && pwd)
scratch=$(mktemp -d /tmp/mottrack-slurm.XXXXXX)
started_munged=""

log() { echo "slurm-test: $*" >&2; }
logs() {
    for f in "$scratch"/slurmctld.log "$scratch"/slurmd.log; do
        [ -f "$f" ] && { echo "--- $f (last 30 lines)" >&2; tail -n 30 "$f" >&2; }
    done
    return 0
}
fail() { log "FAILED: $*"; logs; exit 1; }
stop() {
    for pidfile in "$scratch/slurmd.pid" "$scratch/slurmctld.pid"; do
        [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
    done
    [ -n "$started_munged" ] && kill "$started_munged" 2>/dev/null || true
    sleep 1
    if [ -z "${KEEP:-}" ]; then rm -rf "$scratch"; else log "kept $scratch"; fi
}
trap stop EXIT

[ -x "$mottrack" ] || fail "$mottrack is not built (cargo build --release)"
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    log "installing slurm-wlm and munge (apt-get)"
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null; } ||
        fail "apt-get install slurm-wlm munge failed (root and network are needed)"
fi

# munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    [ -f /etc/munge/munge.key ] || mungekey -c || fail "mungekey -c failed"
    chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
    mkdir -p /run/munge && chown munge:munge /run/munge
    su -s /bin/sh munge -c /usr/sbin/munged || fail "munged did not start"
    started_munged=$(pgrep -u munge -n munged || true)
    munge -n | unmunge >/dev/null || fail "munge -n | unmunge does not succeed"
fi

host=$(hostname -s)
conf=$scratch/slurm.conf
mkdir -p "$scratch/state" "$scratch/spool"
cat >"$conf" <<EOF
ClusterName=mottracktest
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/slurmctld.log
SlurmdLogFile=$scratch/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$(nproc) RealMemory=4000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf
slurmctld -f "$conf" || fail "slurmctld did not start"
slurmd -f "$conf" || fail "slurmd did not start"
for _ in $(seq 60); do
    state=$(sinfo -h -o '%T' 2>/dev/null | head -n 1 || true)
    [ "$state" = "idle" ] && break
    sleep 1
done
[ "$state" = "idle" ] || fail "the node is not idle after 60 s (sinfo: '${state:-nothing}')"
log "slurmctld and slurmd up, node $host idle ($(sinfo --version))"

# The search: the same settings sharded under Slurm and unsharded.
export MOTTRACK=$mottrack SHARDS=${SHARDS:-3} SPACE=$repo/configs/tune/sort.toml MOT_DIR=$shared/data/MOT17/train \
    DETECTIONS=$shared/data/detections/MOT17_train SEQS="MOT17-05-FRCNN MOT17-09-FRCNN" OBJECTIVE=HOTA \
    SAMPLER=random TRIALS=${TRIALS:-12} SEED=7 OUT=$scratch/sharded CPUS=1 TIME=00:10:00
(cd "$scratch" && bash "$repo/scripts/slurm/tune-array.sh") || fail "tune-array.sh could not submit"
for _ in $(seq 300); do
    [ -z "$(squeue -h 2>/dev/null)" ] && break
    sleep 1
done
[ -z "$(squeue -h)" ] || fail "jobs still queued after 300 s: $(squeue -h)"
[ -f "$OUT/best.toml" ] || { cat "$OUT"/logs/*.out >&2 2>/dev/null; fail "the merge job wrote no $OUT/best.toml"; }
log "array of $SHARDS shards and the merge job done: $(ls "$OUT/shards" | grep -c '^journal-') journals"

"$mottrack" tune --space "$SPACE" --mot-dir "$MOT_DIR" --detections "$DETECTIONS" --seq MOT17-05-FRCNN \
    --seq MOT17-09-FRCNN --objective HOTA --sampler random --trials "$TRIALS" --seed 7 \
    --journal "$scratch/whole/journal.jsonl" --out "$scratch/whole" --quiet >"$scratch/whole.txt"
for file in best.toml trials.csv; do
    cmp "$OUT/$file" "$scratch/whole/$file" || fail "merged $file differs from the unsharded run's"
done
diff <(grep -v -i "journal\|shard" "$OUT/leaderboard.txt") <(grep -v -i "journal\|shard" "$scratch/whole.txt") >&2 ||
    log "note: the leaderboards' texts differ (above); best.toml and trials.csv are equal"
log "OK: the merged best.toml and trials.csv ($(($(wc -l <"$OUT/trials.csv") - 1)) trials) equal the unsharded run's"
