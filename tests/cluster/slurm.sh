#!/usr/bin/env bash
# The cluster path of docs/cluster.md on a real Slurm: this machine as a one-node cluster, Slurm from the
# distribution's packages, munged/slurmctld/slurmd on a configuration in a temporary folder. It submits
# examples/cluster/validate-array.sbatch (4 tasks) and merge.sbatch (afterok), checks that the merged study
# is byte for byte the unsharded run, then deletes one shard, checks that the merge refuses and names the
# task to re-run, re-runs that task alone and checks the merge again. Then the same for a ride sweep:
# examples/cluster/ride-sweep.sbatch (4 tasks, the time domain on the quarter car) + merge.sbatch against
# the unsharded sweep.
#
# Needs root (apt-get, the daemons) and a built binary: target/release/seatdyn, or SEATDYN=path. Run by
# .ci/run; by hand: `bash tests/cluster/slurm.sh`. The daemons are stopped by their pid files on any exit;
# daemons left by an earlier run that was killed are stopped first. Nothing outside the temporary folder
# is used except the installed packages.
set -euo pipefail

started=$(date +%s.%N)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
seatdyn=${SEATDYN:-$repo/target/release/seatdyn}
examples=$repo/examples/cluster
base=${TMPDIR:-/tmp}
work=""
policy_rc=""       # a policy-rc.d this script created (removed again)
passed=false
install_note="Slurm was installed already"

say() { echo "tests/cluster/slurm.sh: $*" >&2; }
fail() {
  say "FAIL: $*"
  exit 1
}
elapsed() { echo "$(date +%s.%N) $1" | awk '{printf "%.1f", $1 - $2}'; }

# Stops the daemon whose pid file is $1, if it is still one of ours (not a pid reused by another program).
stop_daemon() {
  local pid_file=$1 pid _
  [ -s "$pid_file" ] || return 0
  pid=$(cat "$pid_file")
  if [ -n "$pid" ] && grep -qaE 'munged|slurmctld|slurmd' "/proc/$pid/cmdline" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$pid_file"
}

stop_all() {
  local dir=$1
  stop_daemon "$dir/slurmd.pid"
  stop_daemon "$dir/slurmctld.pid"
  stop_daemon "$dir/munged.pid"
}

cleanup() {
  local status=$?
  trap - EXIT INT TERM
  [ -n "$policy_rc" ] && rm -f "$policy_rc"
  if [ -n "$work" ]; then
    stop_all "$work"
    if [ "$passed" = true ]; then
      rm -rf "$work"
    else
      for f in "$work"/apt.log "$work"/slurmctld.log "$work"/slurmd.log "$work"/munge/munged.log "$work"/*.out; do
        [ -s "$f" ] || continue
        echo "----- $f (last 30 lines)" >&2
        tail -n 30 "$f" >&2
      done
      say "logs and files kept in $work"
    fi
  fi
  if [ "$passed" = true ]; then
    say "passed in $(elapsed "$started") s wall time ($install_note)"
  else
    say "failed after $(elapsed "$started") s"
    [ "$status" -ne 0 ] || status=1
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

[ "$(id -u)" -eq 0 ] || fail "needs root (apt-get install, munged, slurmctld, slurmd)"
[ -x "$seatdyn" ] || fail "no seatdyn binary at $seatdyn: build it (cargo build --release --all-targets) or set SEATDYN"

# Daemons of an earlier run that was killed before its trap ran: their folder names them.
for old in "$base"/seatdyn-slurm.*; do
  [ -d "$old" ] || continue
  if [ -s "$old/owner.pid" ] && kill -0 "$(cat "$old/owner.pid")" 2>/dev/null; then
    continue # another run of this test, still going
  fi
  say "stopping the daemons of an earlier run in $old"
  stop_all "$old"
  rm -rf "$old"
done

work=$(mktemp -d "$base/seatdyn-slurm.XXXXXX")
echo $$ >"$work/owner.pid"
chmod 755 "$work"

# --- Slurm and munge from the distribution's packages.
install_started=$(date +%s.%N)
if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null &&
  command -v munged >/dev/null; then
  say "Slurm is installed: $(slurmctld -V)"
else
  command -v apt-get >/dev/null || fail "Slurm is not installed and there is no apt-get to install it"
  export DEBIAN_FRONTEND=noninteractive
  # Packages must not start their services (no init system here; the test starts its own daemons).
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    policy_rc=/usr/sbin/policy-rc.d
    printf '#!/bin/sh\nexit 101\n' >"$policy_rc"
    chmod +x "$policy_rc"
  fi
  packages=(slurm-wlm munge)
  if ! apt-cache show slurm-wlm >/dev/null 2>&1; then
    apt-get update -qq || fail "apt-get update failed: cannot reach the distribution's package archive"
  fi
  if ! apt-get install -y -qq --no-install-recommends "${packages[@]}" >"$work/apt.log" 2>&1; then
    apt-get update -qq || fail "apt-get update failed: cannot reach the distribution's package archive"
    apt-get install -y -qq --no-install-recommends "${packages[@]}" >"$work/apt.log" 2>&1 || {
      tail -n 20 "$work/apt.log" >&2
      fail "apt-get install ${packages[*]} failed: the Slurm packages are not available from this machine's apt sources (Debian: slurm-wlm in main)"
    }
  fi
  if [ -n "$policy_rc" ]; then
    rm -f "$policy_rc"
    policy_rc=""
  fi
  for c in slurmctld slurmd sbatch sinfo munged; do
    command -v "$c" >/dev/null || fail "apt-get installed ${packages[*]}, but there is no $c"
  done
  install_note="installing Slurm took $(elapsed "$install_started") s"
  say "installed $(slurmctld -V): $install_note"
fi

mkdir -p "$work/munge" "$work/state" "$work/spool"
chmod 755 "$work/munge" # munged wants its socket's folder open to all (the key itself is 0400)

# --- munged with its own key, socket and pid file (a munged of the system, if any, is left alone).
socket=$work/munge/munge.socket.2
key=$work/munge/munge.key
mungekey --create --keyfile="$key" 2>/dev/null || dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 400 "$key"
munged --socket="$socket" --key-file="$key" --pid-file="$work/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" ||
  fail "munged did not start (see $work/munge/munged.log)"
munge -n --socket="$socket" | unmunge --socket="$socket" >/dev/null || fail "munge cannot encode and decode a credential"

# --- slurm.conf and cgroup.conf for this one node: free ports, so no other Slurm on the machine matters.
port_in_use() {
  local hex
  hex=$(printf ':%04X' "$1")
  awk -v p="$hex" '$4 == "0A" && substr($2, length($2) - 4) == p { f = 1 } END { exit !f }' \
    /proc/net/tcp /proc/net/tcp6 2>/dev/null
}
free_port() {
  local p=$1
  while port_in_use "$p" || port_in_use "$((p + 1))"; do p=$((p + 2)); done
  echo "$p"
}
ctld_port=$(free_port $((20000 + RANDOM % 20000)))
slurmd_port=$((ctld_port + 1))
node=$(uname -n)
node=${node%%.*} # the short host name, which slurmd looks for in NodeName
cpus=$(nproc)
cat >"$work/slurm.conf" <<EOF
ClusterName=seatdyn-ci
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=ci Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
cat >"$work/cgroup.conf" <<EOF
# Nothing is constrained: proctrack/linuxproc and task/none do not use cgroups (a container may lack them).
CgroupAutomount=no
ConstrainCores=no
ConstrainRAMSpace=no
ConstrainDevices=no
EOF
export SLURM_CONF=$work/slurm.conf

wait_for() { # wait_for SECONDS COMMAND...: polls COMMAND every 0.2 s; false if it never succeeds
  local seconds=$1 _
  shift
  for _ in $(seq $((seconds * 5))); do
    "$@" && return 0
    sleep 0.2
  done
  return 1
}
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start (see $work/slurmctld.log)"
wait_for 20 test -s "$work/slurmctld.pid" || fail "slurmctld wrote no pid file in 20 s (see $work/slurmctld.log)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start (see $work/slurmd.log)"
wait_for 20 test -s "$work/slurmd.pid" || fail "slurmd wrote no pid file in 20 s (see $work/slurmd.log)"
node_idle() { [ "$(sinfo -h -N -n "$node" -o %T 2>/dev/null)" = idle ]; }
wait_for 60 node_idle || fail "node $node is not idle after 60 s: sinfo says $(sinfo -h -N -o '%N %T' 2>&1)"
say "Slurm up: node $node, $cpus CPUs, controller port $ctld_port ($(elapsed "$started") s)"

# --- The study: the example array (4 tasks, one CPU each, so two share the node at a time) + merge.
export SEATDYN=$seatdyn STUDY=$work/study SHARDS=4 VARIANTS=200 SEED=3 VARY='joints.*=±20'
export POSTURES=$repo/postures/normal-no-backrest.yaml
cd "$work"
"$seatdyn" validate "$POSTURES" --variants "$VARIANTS" --vary "$VARY" --seed "$SEED" --threads 2 \
  --report "$work/whole" >/dev/null 2>"$work/whole.log" || fail "the unsharded run failed: $(cat "$work/whole.log")"

submit_array() { # submit_array ARRAY [SCRIPT]: prints the job id
  local out script=${2:-validate-array.sbatch}
  out=$(sbatch --parsable --array="$1" --cpus-per-task=1 "$examples/$script") ||
    fail "sbatch of $script refused"
  echo "${out%%;*}"
}
job_state() { scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2; }
tasks_report() { # one "ArrayTaskId=K JobState=S ExitCode=E" per task of array job $1
  scontrol -o show job 2>/dev/null | grep " ArrayJobId=$1 " |
    awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^(ArrayTaskId|JobState|ExitCode)=/) printf " %s", $i; print "" }'
}
submit_merge() { # submit_merge [SBATCH OPTIONS]: runs merge.sbatch, waits for it; prints its job id
  local out
  out=$(timeout 60 sbatch --parsable --wait "$@" "$examples/merge.sbatch") || true
  [ -n "$out" ] || fail "sbatch of merge.sbatch refused"
  echo "${out%%;*}"
}
merge_after() { # merge_after JOBID: the merge after array job JOBID; fails unless it completed
  local mjid state
  mjid=$(submit_merge --dependency="afterok:$1")
  state=$(job_state "$mjid")
  # A failed task cancels the merge (--kill-on-invalid-dep), and `sbatch --wait` then exits 0: ask the state.
  [ "$state" = COMPLETED ] ||
    fail "the merge job $mjid after array job $1 ended ${state:-unknown}; the array's tasks: $(tasks_report "$1" | sort -t= -k2 -n | paste -sd ";")"
}
same_as_whole() { # same_as_whole WHAT [UNSHARDED DIR]
  local f whole=${2:-$work/whole}
  [ "$(ls "$whole")" = "$(ls "$STUDY/merged")" ] ||
    fail "merged files ($(ls "$STUDY/merged" | tr '\n' ' ')) are not the unsharded run's ($(ls "$whole" | tr '\n' ' '))"
  for f in "$whole"/*; do
    cmp "$f" "$STUDY/merged/$(basename "$f")" || fail "$1: merged $(basename "$f") differs from the unsharded run"
  done
}

study_started=$(date +%s.%N)
jid=$(submit_array 1-"$SHARDS")
merge_after "$jid"
same_as_whole "4 shards"
say "array $jid (4 tasks) + merge: $(ls "$STUDY/merged" | wc -l) files byte-identical to the unsharded run ($(elapsed "$study_started") s)"

# --- A failed task: its shard is missing; the merge refuses and names the task to re-run.
find "$STUDY" -path '*/shard-[124]/*' -printf '%p %T@\n' | sort >"$work/others.before"
rm -f "$STUDY"/shard-3/*
rm -rf "$STUDY/merged"
mjid=$(submit_merge)
[ "$(job_state "$mjid")" = FAILED ] || fail "the merge with shard 3 missing ended $(job_state "$mjid"), not FAILED"
message=$(cat "$work/seatdyn-merge-$mjid.out" 2>/dev/null) || fail "the refused merge job left no log"
grep -q "array task 3" <<<"$message" || fail "the merge's message does not name task 3: $message"
[ ! -e "$STUDY/merged" ] || fail "the refused merge wrote $STUDY/merged"
say "merge without shard 3 refused: $(grep -m1 'array task 3' <<<"$message")"

jid=$(submit_array 3)
merge_after "$jid"
find "$STUDY" -path '*/shard-[124]/*' -printf '%p %T@\n' | sort >"$work/others.after"
cmp -s "$work/others.before" "$work/others.after" || fail "re-running task 3 touched other shards' files"
same_as_whole "after re-running task 3"
say "task 3 re-run alone (job $jid), other shards untouched, merge byte-identical again"

# --- A ride sweep: 3 road classes × 4 speeds in the time domain (60 s rides of the quarter car) on the
# example array, against the unsharded sweep.
export STUDY=$work/ride-study SHARDS=4 POSTURE=$repo/postures/vehicles/quarter-car.yaml
export ROADS=A,C,E SPEEDS=10:25:5 METHOD=time DURATION=60 SEED=2
"$seatdyn" ride "$POSTURE" --road "$ROADS" --speed "$SPEEDS" --duration "$DURATION" --seed "$SEED" \
  --threads 2 --report "$work/ride-whole" >/dev/null 2>"$work/ride-whole.log" ||
  fail "the unsharded ride sweep failed: $(cat "$work/ride-whole.log")"
study_started=$(date +%s.%N)
jid=$(submit_array 1-"$SHARDS" ride-sweep.sbatch)
merge_after "$jid"
same_as_whole "ride sweep, 4 shards" "$work/ride-whole"
say "ride sweep array $jid (4 tasks) + merge: $(ls "$STUDY/merged" | wc -l) files byte-identical to the unsharded sweep ($(elapsed "$study_started") s)"

passed=true
