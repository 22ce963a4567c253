#!/usr/bin/env bash
# The sample's art drop checked on a real Slurm cluster of one node started
# here: munged, slurmctld and slurmd as root with a generated slurm.conf in a
# scratch folder, the drop submitted by scripts/check-on-slurm as an array of
# 3 tasks and a dependent merge, the merged verdicts compared with an
# unsharded check. The daemons it started are stopped by their pids.
# Exits 77 (ctest: skipped), saying why, only where the daemons cannot start.
# Usage: slurm_test.sh PANOPREP SOURCE_DIR
set -u
bin=$1
src=$2
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL [slurm]: $*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || skip "needs root to start munged, slurmctld and slurmd"
for d in munged slurmctld slurmd sbatch sinfo; do
  command -v "$d" >/dev/null || PATH=$PATH:/usr/sbin command -v "$d" >/dev/null || skip "$d is not installed (scripts/setup installs slurm-wlm and munge)"
done
export PATH=$PATH:/usr/sbin

D=$(mktemp -d /tmp/panoprep-slurm.XXXXXX)
chmod 755 "$D"
stop_daemons() {
  for p in slurmd slurmctld munged; do
    [[ -s "$D/$p.pid" ]] && kill "$(cat "$D/$p.pid")" 2>/dev/null
  done
  sleep 1
  for p in slurmd slurmctld munged; do
    [[ -s "$D/$p.pid" ]] && kill -9 "$(cat "$D/$p.pid")" 2>/dev/null
  done
  rm -rf "$D"
}
trap stop_daemons EXIT

# Ports of its own (two clusters on one machine must not meet).
base=$((20000 + ($$ % 20000)))
host=$(hostname -s)
mkdir -p "$D/state" "$D/spool" "$D/log"
head -c 1024 /dev/urandom >"$D/munge.key"
chmod 400 "$D/munge.key"
munged --force --key-file="$D/munge.key" --socket="$D/munge.socket" --pid-file="$D/munged.pid" \
  --log-file="$D/log/munged.log" --seed-file="$D/munge.seed" || skip "munged cannot start: $(cat "$D/log/munged.log" 2>/dev/null)"
cat >"$D/slurm.conf" <<EOF
ClusterName=panoprep-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$D/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
SlurmctldPort=$base
SlurmdPort=$((base + 1))
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=farm Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$D/slurm.conf
slurmctld -f "$SLURM_CONF" || skip "slurmctld cannot start: $(tail -5 "$D/log/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd cannot start: $(tail -5 "$D/log/slurmd.log" 2>/dev/null)"
up=0
for _ in $(seq 60); do
  if sinfo -h -o %t 2>/dev/null | grep -qx idle; then up=1; break; fi
  sleep 0.5
done
((up)) || skip "the node did not come up in 30 s: $(sinfo 2>&1 | tail -2); $(tail -3 "$D/log/slurmd.log")"
echo "slurm: one-node cluster $host up (ports $base, $((base + 1)))"

# The sample's drop, then the same drop unsharded and through the farm.
"$bin" sample "$D/s" --detail 0.02 --reference-width 256 >/dev/null 2>&1 || fail "sample"
t0=$(date +%s.%N)
"$bin" check "$D/s/drop.json" --report-dir "$D/local" >"$D/local.txt" 2>&1
[[ $? -eq 1 ]] || fail "the unsharded check: $(cat "$D/local.txt")"
t1=$(date +%s.%N)
PANOPREP="$bin" "$src/scripts/check-on-slurm" "$D/s/drop.json" 3 "$D/farm" >"$D/farm.txt" 2>&1
rc=$?
t2=$(date +%s.%N)
[[ $rc -eq 1 ]] || fail "check-on-slurm exited $rc, expected 1 (the drop has failing scenes): $(cat "$D/farm.txt")
$(tail -20 "$D"/farm/*.log "$D/log/slurmctld.log" 2>/dev/null)"
for i in 1 2 3; do
  grep -q "\"shard\": \"$i/3\"" "$D/farm/shard-$i/report.json" || fail "shard $i/3 did not report"
done
python3 - "$D/local/report.json" "$D/farm/report.json" <<'PY' || fail "the farm's verdicts differ from the unsharded ones"
import json, sys
def verdicts(path):
    return sorted((s["name"], s["status"], [(c["code"], c["status"], c["value"]) for c in s["checks"]])
                  for s in json.load(open(path))["scenes"])
a, b = verdicts(sys.argv[1]), verdicts(sys.argv[2])
assert len(a) == 5 and a == b, (a, b)
PY
printf 'slurm: the sample drop in %.1f s on this machine, %.1f s through Slurm (3 tasks and a merge)\n' \
  "$(awk "BEGIN{print $t1 - $t0}")" "$(awk "BEGIN{print $t2 - $t1}")"
echo "ok [slurm]"
