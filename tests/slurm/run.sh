#!/usr/bin/env bash
# Runs a tiny study as a Slurm array on a private single-node Slurm on localhost, collects it,
# and checks the table against an unsharded run. Installs slurm-wlm and munge with apt when
# they are missing (needs root), starts private daemons, and tears them down at exit.
#
# Exit codes: 0 passed; 77 skipped (the machine cannot run a local Slurm: the reason is
# printed); anything else failed.
#
#   tests/slurm/run.sh PDSTUDY_BINARY
set -uo pipefail
bin=$(realpath "${1:?usage: run.sh PDSTUDY_BINARY}")
here=$(cd "$(dirname "$0")/../.." && pwd)
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }

[ "$(id -u)" = 0 ] || skip "needs root to install and run slurmctld/slurmd"
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null || ! command -v sbatch >/dev/null; then
  command -v apt-get >/dev/null || skip "no apt-get to install slurm-wlm and munge"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      slurmctld slurmd slurm-client munge) >/dev/null 2>&1 || skip "apt-get could not install slurmctld slurmd slurm-client munge"
fi
for port in 6817 6818; do
  if (exec 3<>/dev/tcp/127.0.0.1/$port) 2>/dev/null; then skip "port $port is in use (another Slurm?)"; fi
done

w=$(mktemp -d /tmp/pdstudy-slurm.XXXXXX)
chmod 0755 "$w"
pids=()
cleanup() {
  scancel --full --quiet -u root >/dev/null 2>&1 || true
  [ -f "$w/slurm.conf" ] && SLURM_CONF="$w/slurm.conf" scontrol shutdown >/dev/null 2>&1 || true
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill "$p" 2>/dev/null || true
  done
  [ -f "$w/munged.pid" ] && kill "$(cat "$w/munged.pid")" 2>/dev/null || true
  rm -rf "$w"
}
trap cleanup EXIT

# munge: private key, socket, pid, log and seed files (socket dir 0755, key/seed dirs 0700).
mkdir -p "$w/sock" "$w/key" "$w/seed" && chmod 0755 "$w/sock" && chmod 0700 "$w/key" "$w/seed"
mungekey -c -k "$w/key/munge.key" >/dev/null 2>&1 || skip "mungekey failed"
munged --force -S "$w/sock/munge.socket" --key-file="$w/key/munge.key" --pid-file="$w/munged.pid" \
  --log-file="$w/munged.log" --seed-file="$w/seed/munged.seed" || skip "munged would not start: $(tail -1 "$w/munged.log" 2>/dev/null)"

host=$(hostname -s)
node=$(slurmd -C 2>/dev/null | head -1 | sed -E 's/RealMemory=([0-9]+)/RealMemory=\1/')
mem=$(echo "$node" | grep -oE 'RealMemory=[0-9]+' | cut -d= -f2)
cpus=$(echo "$node" | grep -oE 'CPUs=[0-9]+' | cut -d= -f2)
[ -n "$mem" ] && [ -n "$cpus" ] || skip "slurmd -C did not describe the node"
mem=$((mem * 9 / 10))
mkdir -p "$w/state" "$w/spool" "$w/log"
cat > "$w/slurm.conf" <<CONF
ClusterName=pdstudy-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$w/sock/munge.socket
StateSaveLocation=$w/state
SlurmdSpoolDir=$w/spool
SlurmctldPidFile=$w/slurmctld.pid
SlurmdPidFile=$w/slurmd.pid
SlurmctldLogFile=$w/log/slurmctld.log
SlurmdLogFile=$w/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
echo "CgroupPlugin=cgroup/v1" > "$w/cgroup.conf"
export SLURM_CONF="$w/slurm.conf"
slurmctld -f "$SLURM_CONF" || skip "slurmctld would not start"
sleep 0.5; [ -f "$w/slurmctld.pid" ] && pids+=("$(cat "$w/slurmctld.pid")")
slurmd -f "$SLURM_CONF" -N "$host" || skip "slurmd would not start: $(tail -2 "$w/log/slurmd.log" 2>/dev/null)"
sleep 0.5; [ -f "$w/slurmd.pid" ] && pids+=("$(cat "$w/slurmd.pid")")
for _ in $(seq 100); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %t 2>/dev/null | grep -q idle || skip "the node never became idle: $(tail -2 "$w/log/slurmctld.log")"

# The study: 2 × 2 grid × 2 seeds of a coarse plate, run as a 3-task array, then collected.
cat > "$w/study.toml" <<TOML
[study]
name = "slurm-test"
scene = "notched-plate"
seeds = 2
output = "$w/out"
[scene]
resolution = 0.25
[loading]
end_time = 40e-6
[grid]
heterogeneity = [0.0, 0.05]
load = [2e6, 4e6]
TOML
cd "$w"
job=$(PDSTUDY_BIN="$bin" sbatch --parsable --array=0-2 --cpus-per-task=1 --output="$w/task-%a.log" \
      "$here/studies/slurm/array.sbatch" "$w/study.toml") || fail "sbatch refused the array"
for _ in $(seq 600); do [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break; sleep 0.2; done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "the array did not finish in 120 s"
codes=$(scontrol show job "$job" 2>/dev/null | grep -oE 'ExitCode=[0-9]+:[0-9]+' | sort -u)
echo "array $job exit codes: $codes"
echo "$codes" | grep -qv 'ExitCode=0:0' && { cat "$w"/task-*.log; fail "a task failed"; }
"$bin" collect "$w/out" || fail "collect failed"
"$bin" run "$w/study.toml" 2>"$w/rerun.log" >/dev/null || fail "rerun failed"
grep -q "8 already stored, 0 run now" "$w/rerun.log" || { cat "$w/rerun.log"; fail "the array did not store every run"; }
# The two M = 0 points' seeds share one run each (nothing is random at M = 0): 6 records.
n=$(find "$w/out/runs" -name '*.json' | wc -l)
[ "$n" = 6 ] || fail "expected 6 stored runs (8 planned, 2 shared by the M = 0 seeds), found $n"
echo "PASS: 3 Slurm array tasks ran the 8 planned runs (6 distinct); collect merged them"
