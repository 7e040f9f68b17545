#!/bin/sh
# A one-node Slurm cluster on localhost for the farm tests, everything under a temporary directory:
# a munge key and munged on its own socket, slurmctld and slurmd (node "farmnode", this machine's
# CPUs, two at most) from a generated slurm.conf on free ports, no accounting.
#   cluster.sh start STATE_FILE   starts it; writes the cluster's directory to STATE_FILE
#                                 (SLURM_CONF is that directory's slurm.conf). Exit 77 (skipped),
#                                 saying why, where Slurm cannot run here: not root, slurm-wlm or
#                                 munge not installed (bash setup.sh deps installs both), or no
#                                 cgroup hierarchy mounted (a chroot or bare container). Anything
#                                 else that keeps it from starting fails, with the daemons' logs.
#   cluster.sh stop STATE_FILE    stops the daemons (by the pids in their pid files, each checked to
#                                 be ours) and removes the directory
set -u
PATH=$PATH:/usr/sbin:/sbin  # the daemons, where a non-login shell leaves them off PATH
cmd=${1:-}
state=${2:-}
[ -n "$state" ] || { echo "usage: cluster.sh start|stop STATE_FILE"; exit 2; }

stop() {
    dir=$1
    [ -d "$dir" ] || return 0
    for p in slurmctld slurmd munged; do
        f=$dir/$p.pid
        [ -s "$f" ] || continue
        pid=$(cat "$f")
        # Only our own daemon: the pid file's process must run from this directory's config.
        if [ -r "/proc/$pid/cmdline" ] && tr '\0' ' ' < "/proc/$pid/cmdline" | grep -q "$dir"; then
            kill "$pid" 2>/dev/null
            i=0
            while kill -0 "$pid" 2>/dev/null && [ $i -lt 10 ]; do sleep 0.1; i=$((i + 1)); done
            kill -9 "$pid" 2>/dev/null
        fi
    done
    rm -rf "$dir"
}

if [ "$cmd" = stop ]; then
    [ -s "$state" ] && stop "$(cat "$state")"
    rm -f "$state"
    exit 0
fi
[ "$cmd" = start ] || { echo "usage: cluster.sh start|stop STATE_FILE"; exit 2; }

# Skipped: the reason goes to the output and to STATE_FILE.skipped, which the cases print.
skip() {
    echo "skipped: $1" | tee "$state.skipped"
    exit 77
}
mkdir -p "$(dirname "$state")" || exit 1  # a fresh build tree has no farm-tests/ yet
rm -f "$state.skipped"
[ "$(id -u)" = 0 ] || skip "the farm tests start slurmd, which runs jobs as their user and needs root (CI runs as root)"
for tool in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
    command -v "$tool" >/dev/null 2>&1 ||
        skip "$tool is not installed; the farm tests need Debian's slurm-wlm and munge (bash setup.sh deps installs them)"
done

# slurmd (22.05) starts its cgroup plugin whatever the config says, and fails where no cgroup
# hierarchy is mounted: a chroot or a container given an empty /sys/fs/cgroup.
[ -n "$(ls -A /sys/fs/cgroup 2>/dev/null)" ] ||
    skip "no cgroup hierarchy at /sys/fs/cgroup (a chroot or container?): slurmd cannot start without one"

[ -s "$state" ] && stop "$(cat "$state")"
dir=$(mktemp -d /tmp/smash-farm-cluster.XXXXXX) || exit 1
echo "$dir" > "$state"
fail() {
    echo "the one-node Slurm cluster did not start: $1"
    for f in "$dir"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }; done
    stop "$dir"
    rm -f "$state"
    exit 1
}

mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 700 "$dir/munge"
dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 2>/dev/null && chmod 400 "$dir/munge/munge.key"
munged --force --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/munged.pid" \
       --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" </dev/null >/dev/null 2>&1 ||
    fail "munged would not start"

# Two CPUs at most, whatever the machine has: a 4-task array then runs two tasks at a time, so
# the later ones start after the first have filled the shared kernel cache (a test checks it).
cpus=$(nproc)
[ "$cpus" -gt 2 ] && cpus=2
attempt=0
while :; do
    attempt=$((attempt + 1))
    # Ports from the pid and the time, two apart; a pair in use makes slurmctld exit: try another.
    base=$(( 20000 + ($$ * 37 + $(date +%s) * 11 + attempt * 101) % 40000 ))
    cat > "$dir/slurm.conf" <<CONF
ClusterName=smashfarm
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=900
KillWait=2
InactiveLimit=0
NodeName=farmnode NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=farm Nodes=farmnode Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$dir/slurm.conf"
    setsid slurmctld -D -c -f "$SLURM_CONF" </dev/null >>"$dir/slurmctld.out" 2>&1 &
    setsid slurmd -D -N farmnode -f "$SLURM_CONF" </dev/null >>"$dir/slurmd.out" 2>&1 &
    i=0
    while [ $i -lt 150 ]; do
        if sinfo -h -n farmnode -o %t 2>/dev/null | grep -q '^idle'; then
            echo "one-node Slurm cluster up in $dir (ports $base, $((base + 1)); $cpus CPUs)"
            exit 0
        fi
        if grep -q "Address already in use" "$dir/slurmctld.log" "$dir/slurmd.log" 2>/dev/null && [ $attempt -lt 5 ]; then
            break
        fi
        sleep 0.2
        i=$((i + 1))
    done
    [ $i -lt 150 ] || fail "farmnode was not idle after 30 s"
    # Ports taken: stop what started and go again on others.
    for p in slurmctld slurmd; do [ -s "$dir/$p.pid" ] && kill -9 "$(cat "$dir/$p.pid")" 2>/dev/null; done
    rm -f "$dir/slurmctld.log" "$dir/slurmd.log" "$dir/slurmctld.pid" "$dir/slurmd.pid"
    sleep 0.5
done
