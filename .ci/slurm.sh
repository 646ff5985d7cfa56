#!/usr/bin/env bash
# A real one-node Slurm cluster (Debian's slurm-wlm and munge): an 8-task job array of a small
# Monte Carlo and its dependent merge job; the merged outputs must be the unsharded run's bytes.
# The daemons are stopped whatever happens. Needs root (CI machines are fresh and ours).
set -euo pipefail
cd "$(dirname "$0")/.."
ascent="$(pwd)/target/ci/ascent"
[ -x "$ascent" ] || { echo "slurm.sh: build first (cargo test --profile ci)"; exit 1; }
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi
work=$(mktemp -d /tmp/ascent-slurm.XXXXXX)
chmod 755 "$work"
host=$(hostname -s)
mkdir -p "$work"/{state,spool,run}
started_munge=""
cleanup() {
    for p in "$work/run/slurmd.pid" "$work/run/slurmctld.pid"; do
        [ -f "$p" ] && kill "$(cat "$p")" 2>/dev/null || true
    done
    [ -n "$started_munge" ] && [ -f /run/munge/munged.pid ] && kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
    sleep 1
    rm -rf "$work"
}
trap cleanup EXIT
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    install -d -o munge -g munge -m 0755 /run/munge
    runuser -u munge -- munged
    started_munge=1
fi
munge -n | unmunge >/dev/null
cat > "$work/slurm.conf" <<CONF
ClusterName=local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MaxArraySize=100001
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
    sinfo -h -o %T 2>/dev/null | grep -q idle && break
    sleep 1
done
sinfo
# The unsharded run, then the same as an 8-task array and its merge.
"$ascent" montecarlo problems/aerobee150a.json --samples 400 --out "$work/whole" >/dev/null
ids=$(ASCENT="$ascent" deploy/slurm/submit.sh 8 montecarlo problems/aerobee150a.json "$work/job" --samples 400)
echo "submitted: $ids"
export ASCENT="$ascent"
for _ in $(seq 180); do
    [ -z "$(squeue -h 2>/dev/null)" ] && break
    sleep 1
done
[ -z "$(squeue -h)" ] || { echo "slurm.sh: jobs still queued after 3 minutes"; squeue; exit 1; }
ls "$work/job/shards"
[ "$(ls "$work/job/shards" | wc -l)" -eq 8 ] || { echo "slurm.sh: not 8 shards"; cat "$work"/job/*.log; exit 1; }
for f in samples.csv statistics.json footprint.kml impacts.svg impacts.png distributions.svg distributions.png report.html; do
    cmp "$work/whole/$f" "$work/job/merged/$f" || { echo "slurm.sh: $f differs"; cat "$work"/job/*.log; exit 1; }
done
echo "slurm.sh: 8 array tasks and the merge job gave the unsharded run's bytes"
