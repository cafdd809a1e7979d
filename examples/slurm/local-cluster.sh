#!/bin/bash
# Starts a single-node Slurm (slurmctld + slurmd on this machine, Debian's
# slurm-wlm and munge, run as root) and runs the example against it: a small
# sharded Monte Carlo through submit.sh, checked byte for byte against the
# same batch run unsharded. Used by the tests (`cargo xtask test` runs it when
# slurm-wlm is installed; .ci/run installs it). Usage: local-cluster.sh SPURDYN
set -euo pipefail
spurdyn="$(realpath "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d /tmp/spurdyn-slurm.XXXXXX)"
host="$(hostname -s)"
cpus="$(nproc)"
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))

mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=spurdyn-test
SlurmctldHost=${host}
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
JobAcctGatherType=jobacct_gather/none
NodeName=${host} CPUs=${cpus} RealMemory=${mem} State=UNKNOWN
PartitionName=main Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
printf 'ConstrainCores=no\n' > /etc/slurm/cgroup.conf

stop() {
    pkill -x slurmd 2>/dev/null || true
    pkill -x slurmctld 2>/dev/null || true
    pkill -x munged 2>/dev/null || true
}
trap stop EXIT
stop
if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
chmod 400 /etc/munge/munge.key
runuser -u munge -- /usr/sbin/munged --force
slurmctld
slurmd
for _ in $(seq 1 60); do
    if sinfo -h -o %T 2>/dev/null | grep -qE 'idle|mix|alloc'; then break; fi
    sleep 1
done
sinfo

cd "$work"
cp "$here"/*.sbatch "$here"/submit.sh .
export SPURDYN="$spurdyn" RUNS="$work/runs" SAMPLES=6 EXTRA_ARGS="--static --t-end 1.5"
./submit.sh 3
for _ in $(seq 1 300); do
    if [ -z "$(squeue -h)" ]; then break; fi
    sleep 1
done
test -z "$(squeue -h)" || { echo "jobs still queued after 5 minutes" >&2; squeue; exit 1; }
"$spurdyn" montecarlo --scenario paper-baseline --samples 6 --seed0 1 --threads 1 --quiet \
    --static --t-end 1.5 --out "$work/single"
for f in montecarlo.csv batch.json statistics.json histogram.png; do
    cmp "$work/single/$f" "$RUNS/merged/$f"
done
echo "slurm example: 3 array tasks and the merge reproduce the unsharded run ($work)"
