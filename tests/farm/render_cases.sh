#!/bin/sh
# smash-render's frame ranges, tasks and --resume, and smash-farm --local, without Slurm.
# usage: render_cases.sh CASE WORK_DIR   with SMASH_RENDER, SMASH_FARM and EXR_CHECK in the
# environment (the programs). Each case prints what it checked and exits 0, or 1 naming what failed.
set -u
case_name=$1
work=$2/$case_name
render=$SMASH_RENDER
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$work" || exit 1
small="--width 160 --height 90 --threads 1"

fail() { echo "FAILED: $*"; exit 1; }
# The frame numbers of the EXR files in a folder, as "0 3 6".
frames_in() { ls "$1" 2>/dev/null | sed -n 's/^[a-z]*_0*\([0-9][0-9]*\)\.exr$/\1/p' | sort -n | uniq | tr '\n' ' ' | sed 's/ $//'; }
expect_frames() {
    got=$(frames_in "$1")
    [ "$got" = "$2" ] || fail "$1 holds frames '$got', expected '$2'"
    echo "$1: frames $got"
}
run() {  # run NAME ARGS...: smash-render, output to NAME.log, status in $rc
    name=$1
    shift
    "$render" "$@" > "$name.log" 2>&1
    rc=$?
}
expect_line() {  # expect_line LOG PATTERN
    grep -q -- "$2" "$1" || { cat "$1"; fail "$1 has no line matching '$2'"; }
}

case $case_name in
FrameRange)
    run range phong $small --frames 6 --frame-range 2:4 --out seq/
    [ $rc -eq 0 ] || { cat range.log; fail "exit $rc"; }
    expect_frames seq "2 3 4"
    expect_line range.log "smash-render: frames 2-4 of 2-4: 3 rendered, 0 kept; kernels: "
    run alone phong $small --frame-range 5:6 --out alone/
    [ $rc -eq 0 ] || { cat alone.log; fail "exit $rc"; }
    expect_frames alone "5 6"  # without --frames the sequence ends at the range's end
    ;;
TaskStrided)
    run task phong $small --frames 7 --task 1/3 --out seq/
    [ $rc -eq 0 ] || { cat task.log; fail "exit $rc"; }
    expect_frames seq "1 4"
    expect_line task.log "smash-render: task 1/3, frames 1,4 of 0-6: 2 rendered"
    run ranged phong $small --frames 10 --frame-range 3:9 --task 2/3 --out ranged/
    expect_frames ranged "5 8"
    run none phong $small --frames 2 --task 2/3 --out none/
    [ $rc -eq 0 ] || { cat none.log; fail "a task with no frames: exit $rc"; }
    expect_frames none ""
    expect_line none.log "frames none of 0-1: 0 rendered"
    ;;
TaskFromSlurmEnvironment)
    # ids 4, 6, 8 (sbatch --array=4-8:2): id 6 is task 1 of 3.
    SLURM_ARRAY_TASK_ID=6 SLURM_ARRAY_TASK_MIN=4 SLURM_ARRAY_TASK_MAX=8 SLURM_ARRAY_TASK_STEP=2 \
        SLURM_ARRAY_TASK_COUNT=3 run env phong $small --frames 7 --out seq/
    [ $rc -eq 0 ] || { cat env.log; fail "exit $rc"; }
    expect_frames seq "1 4"
    expect_line env.log "task 1/3 (SLURM_ARRAY_TASK_ID=6, _MIN=4, _MAX=8, _STEP=2, _COUNT=3)"
    # --task wins over the environment.
    SLURM_ARRAY_TASK_ID=6 SLURM_ARRAY_TASK_MIN=4 SLURM_ARRAY_TASK_MAX=8 SLURM_ARRAY_TASK_STEP=2 \
        SLURM_ARRAY_TASK_COUNT=3 run given phong $small --frames 3 --task 0/1 --out all/
    expect_frames all "0 1 2"
    # ids 1, 3 and 4 (--array=1,3,4) say nothing about a share: refused, asking for --task.
    SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=4 SLURM_ARRAY_TASK_COUNT=3 \
        run uneven phong $small --frames 7 --out uneven/
    [ $rc -eq 2 ] || { cat uneven.log; fail "an uneven array: exit $rc, expected 2"; }
    expect_line uneven.log "not evenly spaced .*give --task I/M"
    expect_frames uneven ""
    ;;
TasksMakeTheSequence)
    # Three tasks' frames are the one-process sequence byte for byte (header included).
    for i in 0 1 2; do
        run task$i phong $small --frames 8 --task $i/3 --out tasks/ || true
        [ $rc -eq 0 ] || { cat task$i.log; fail "task $i: exit $rc"; }
    done
    run whole phong --width 160 --height 90 --threads 2 --frames 8 --out whole/
    expect_frames tasks "0 1 2 3 4 5 6 7"
    for f in whole/*.exr; do cmp "$f" "tasks/$(basename "$f")" || fail "$(basename "$f") differs"; done
    echo "8 frames of 3 tasks (1 thread) identical to one process (2 threads)"
    ;;
Resume)
    run first phong $small --frames 5 --out seq/
    [ $rc -eq 0 ] || { cat first.log; fail "exit $rc"; }
    run again phong $small --frames 5 --out seq/ --resume
    expect_line again.log "frames 0-4 of 0-4: 0 rendered, 5 kept"
    # One frame gone, one cut short, one from another scene's header: those three again.
    rm seq/phong_0001.exr
    head -c 2000 seq/phong_0002.exr > seq/cut && mv seq/cut seq/phong_0002.exr
    run other marble --width 160 --height 90 --threads 1 --frame-range 3:3 --out m/
    mv m/marble_0003.exr seq/phong_0003.exr
    run third phong $small --frames 5 --out seq/ --resume
    [ $rc -eq 0 ] || { cat third.log; fail "exit $rc"; }
    expect_line third.log "frames 0-4 of 0-4: 3 rendered, 2 kept"
    expect_line third.log "frame 2: rendering again (resume): cannot read EXR"
    expect_line third.log "frame 3: rendering again (resume): its header's smashRender is 'scene=marble"
    "$EXR_CHECK" seq/*.exr > check.log || { cat check.log; fail "a frame does not read back"; }
    # Other options: nothing kept.
    run fast phong $small --frames 5 --out seq/ --resume --tier fast
    expect_line fast.log "frames 0-4 of 0-4: 5 rendered, 0 kept"
    run size phong --width 161 --height 90 --threads 1 --frames 5 --out seq/ --resume
    expect_line size.log "frames 0-4 of 0-4: 5 rendered, 0 kept"
    ;;
ResumeAfterKill9)
    # kill -9 in the middle of a sequence: every frame under its final name is whole, and
    # --resume renders exactly the ones missing.
    # marble at 1920x1080 on one thread: a few tenths of a second a frame, so the kill lands inside one.
    big="--width 1920 --height 1080 --threads 1 --frames 6"
    "$render" marble $big --out seq/ > killed.log 2>&1 &
    pid=$!
    i=0
    while ! grep -q "^frame 1 " killed.log 2>/dev/null; do
        sleep 0.05
        i=$((i + 1))
        [ $i -lt 1200 ] || { kill -9 $pid; fail "frame 1 never finished"; }
    done
    kill -9 $pid
    wait $pid 2>/dev/null
    have=$(ls seq/marble_*.exr | wc -l)
    "$EXR_CHECK" seq/marble_*.exr > check.log || { cat check.log; fail "a frame under its final name is partial"; }
    [ "$have" -ge 2 ] && [ "$have" -lt 6 ] || fail "$have frames after the kill, expected 2 to 5"
    echo "killed with $have of 6 frames written, each whole; $(ls -A seq | grep -c '\.tmp$') temporary file(s) left"
    run resume marble $big --out seq/ --resume
    [ $rc -eq 0 ] || { cat resume.log; fail "exit $rc"; }
    expect_line resume.log "frames 0-5 of 0-5: $((6 - have)) rendered, $have kept"
    expect_frames seq "0 1 2 3 4 5"
    ;;
Cache)
    run cold phong $small --frames 1 --out a/ --cache "$work/kernels"
    expect_line cold.log "loaded from disk, .* reused in process (cache $work/kernels)"
    ls "$work/kernels" | grep -q . || fail "--cache left $work/kernels empty"
    run warm phong $small --frames 1 --out b/ --cache "$work/kernels"
    expect_line warm.log "kernels: 0 compiled, [1-9][0-9]* loaded from disk"
    cmp a/phong_0000.exr b/phong_0000.exr || fail "the frames from compiled and loaded kernels differ"
    ;;
BadCommandLines)
    for args in "--task 3/3" "--task 1" "--task -1/2" "--frame-range 5:2" "--frame-range 4" \
                "--frames 5 --frame-range 0:9" "--cache="; do
        run bad phong $small $args --out bad/
        [ $rc -eq 2 ] || { cat bad.log; fail "'$args': exit $rc, expected 2"; }
        echo "'$args': $(head -n 1 bad.log)"
    done
    expect_frames bad ""
    ;;
LocalFarm)
    "$SMASH_FARM" submit phong --frames 12 --tasks 4 --local --parallel 2 --out "$work/farm" -- $small \
        > farm.log 2>&1
    rc=$?
    cat farm.log
    [ $rc -eq 0 ] || fail "smash-farm --local: exit $rc"
    expect_line farm.log "12 of 12 frame(s) verified"
    run whole phong $small --frames 12 --out whole/
    for f in whole/*.exr; do cmp "$f" "farm/$(basename "$f")" || fail "$(basename "$f") differs"; done
    echo "12 frames of 4 local tasks identical to one process"
    ;;
FarmBadCommandLines)
    for args in "submit phong" "submit phong --frames 3 --tasks 5" "submit --frames 3" \
                "submit phong --frames 3 -- --out x" "submit phong --frames 3 -- --task 0/2" \
                "submit phong --frames 3 --parallel 2" "submit phong --frames x" "frobnicate" ""; do
        "$SMASH_FARM" $args > bad.log 2>&1
        rc=$?
        [ $rc -eq 2 ] || { cat bad.log; fail "smash-farm $args: exit $rc, expected 2"; }
        echo "smash-farm $args: $(head -n 1 bad.log)"
    done
    "$SMASH_FARM" wait "$work/nothing" > none.log 2>&1
    rc=$?
    [ $rc -eq 1 ] && grep -q "holds no farm" none.log || { cat none.log; fail "wait on no farm: exit $rc"; }
    ;;
*) fail "unknown case $case_name" ;;
esac
echo "$case_name: passed"
