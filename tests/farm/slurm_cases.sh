#!/bin/sh
# smash-farm on the one-node Slurm cluster that cluster.sh started (the Farm.SlurmCluster fixture).
# usage: slurm_cases.sh CASE WORK_DIR STATE_FILE   with SMASH_RENDER, SMASH_FARM and EXR_CHECK in
# the environment. Exit 77 (skipped, saying why) when cluster.sh skipped the cluster.
set -u
case_name=$1
work=$2/$case_name
state=$3
render=$SMASH_RENDER
farm=$SMASH_FARM

fail() { echo "FAILED: $*"; exit 1; }
if [ ! -s "$state" ]; then
    [ -s "$state.skipped" ] && { cat "$state.skipped"; exit 77; }
    fail "the cluster is not running (Farm.SlurmClusterStart failed or did not run)"
fi
export SLURM_CONF="$(cat "$state")/slurm.conf"
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$work" || exit 1
small="--width 160 --height 90"
expect_line() { grep -q -- "$2" "$1" || { cat "$1"; fail "$1 has no line matching '$2'"; }; }

case $case_name in
MatchesOneProcess)
    # 12 frames as a 4-task array; the frames are the one-process render's, byte for byte.
    "$farm" submit phong --frames 12 --tasks 4 --out "$work/slurm" --wait -- $small > farm.log 2>&1
    rc=$?
    cat farm.log
    [ $rc -eq 0 ] || fail "smash-farm: exit $rc"
    expect_line farm.log "12 of 12 frame(s) verified"
    expect_line farm.log "nodes: farmnode (4)"
    expect_line farm.log "Slurm job [0-9]"
    "$render" phong $small --frames 12 --out local/ > local.log 2>&1 || { cat local.log; fail "the local render failed"; }
    n=0
    for f in local/*.exr; do
        cmp "$f" "slurm/$(basename "$f")" || fail "$(basename "$f") differs from the one-process frame"
        n=$((n + 1))
    done
    [ $n -eq 12 ] || fail "$n local frames"
    echo "12 frames of a 4-task Slurm array identical to one process"
    # The shared cache: the tasks that started after the first ones loaded kernels.
    grep -q "kernels [0-9]* compiled / [1-9][0-9]* loaded" farm.log || fail "no task loaded a kernel from the shared cache"
    ;;
KilledTaskResubmitted)
    # scancel of one element while it renders: no partial frame; wait resubmits it, and its retry
    # (--resume) renders only the frames it had not finished.
    # marble at 1920x1080: a few tenths of a second a frame on one CPU, so the kill lands inside one.
    "$farm" submit marble --frames 12 --tasks 4 --out "$work/kill" -- --width 1920 --height 1080 > submit.log 2>&1 ||
        { cat submit.log; fail "submit failed"; }
    job=$(sed -n '1s/ .*//p' kill/.smash-farm/submissions)
    log=kill/.smash-farm/logs/task_1.try_0.log
    i=0
    until grep -q "^frame 1 " "$log" 2>/dev/null; do
        sleep 0.05
        i=$((i + 1))
        [ $i -lt 2400 ] || { cat "$log"; scancel "$job"; fail "task 1 never finished its first frame"; }
    done
    scancel "${job}_1"
    echo "cancelled ${job}_1 after its first frame"
    i=0
    until squeue -h -r -t all -j "$job" -o "%K %T" | grep -q "^1 CANCELLED"; do
        sleep 0.1
        i=$((i + 1))
        [ $i -lt 300 ] || { squeue -r -t all -j "$job"; fail "${job}_1 was not cancelled"; }
    done
    have=0
    for f in 1 5 9; do [ -e "kill/marble_000$f.exr" ] && have=$((have + 1)); done
    [ $have -lt 3 ] || fail "task 1 had finished all its frames before the kill: nothing to check"
    ls kill/marble_*.exr > /dev/null 2>&1 && { "$EXR_CHECK" kill/marble_*.exr > check.log || { cat check.log; fail "a partial frame"; }; }
    echo "after the kill: task 1 has $have of its 3 frames, every frame reads back whole"
    "$farm" wait "$work/kill" > wait.log 2>&1
    rc=$?
    cat wait.log
    [ $rc -eq 0 ] || fail "smash-farm wait: exit $rc"
    expect_line wait.log "task 1 attempt 0 failed (CANCELLED with no status file"
    expect_line wait.log "12 of 12 frame(s) verified"
    expect_line kill/.smash-farm/logs/task_1.try_1.log "task 1/4, frames 1-9:4 of 0-11: $((3 - have)) rendered, $have kept"
    [ "$(grep -c resubmitting wait.log)" -eq 1 ] || fail "more than task 1 resubmitted"
    ls -A kill | grep -q '\.tmp$' && fail "temporary files left in kill/"
    "$EXR_CHECK" kill/marble_*.exr > check.log || { cat check.log; fail "a frame does not read back"; }
    echo "task 1 retried: $((3 - have)) frame(s) rendered, $have kept"
    ;;
BadSceneReportedOnce)
    "$farm" submit nosuchscene --frames 4 --tasks 2 --out "$work/bad" --wait -- $small > farm.log 2>&1
    rc=$?
    cat farm.log
    [ $rc -eq 1 ] || fail "smash-farm: exit $rc, expected 1"
    [ "$(grep -c "unknown scene 'nosuchscene'" farm.log)" -eq 1 ] || fail "the message is not there exactly once"
    expect_line farm.log "task(s) 0-1 of 2 failed: smash-render: unknown scene 'nosuchscene'.*not retried"
    expect_line farm.log "4 of 4 frame(s) missing or bad: 0-3"
    grep -q resubmitting farm.log && fail "a bad scene was resubmitted"
    [ "$(wc -l < bad/.smash-farm/submissions)" -eq 1 ] || fail "more than one submission"
    ;;
*) fail "unknown case $case_name" ;;
esac
echo "$case_name: passed"
