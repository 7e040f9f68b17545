#!/bin/sh
# Frames of a farm of mixed nodes, drawn on this host: smash-render draws every example scene
# (accurate tier, two frames, colour and depth) as an AVX-512 node does (16 lanes, the AVX-512
# rasterizer), as an AVX2 node does (8 lanes, SMASH_RASTER_ISA=v3: the AVX2 rasterizer) and with 4
# lanes and the baseline rasterizer (SMASH_RASTER_ISA=base); the EXR files must be the same byte for
# byte. Configurations this CPU cannot run are left out; with fewer than two left the test is
# skipped (exit 77).
# usage: width_nodes.sh SMASH_RENDER WORK_DIR
set -u
render=$1
work=$2
rm -rf "$work" && mkdir -p "$work" || exit 1
scenes=$("$render" --list | awk '{print $1}')
[ -n "$scenes" ] || { echo "smash-render --list named no scene"; exit 1; }
ran=""
for config in 16:v4 8:v3 4:base; do
    width=${config%%:*}
    isa=${config#*:}
    [ "$isa" = v4 ] && isa=""
    dir="$work/w$width"
    mkdir -p "$dir"
    for scene in $scenes; do
        if ! SMASH_SIMD_WIDTH=$width SMASH_RASTER_ISA=$isa "$render" "$scene" --width 320 --height 240 --frames 2 \
                --dt 0.7 --threads 2 --out "$dir/" > "$dir/$scene.log" 2>&1; then
            if grep -q "cannot run $width lanes" "$dir/$scene.log"; then
                echo "$width lanes: not on this CPU"
                rm -rf "$dir"
                continue 2
            fi
            echo "smash-render $scene at $width lanes failed:"; cat "$dir/$scene.log"; exit 1
        fi
    done
    ran="$ran $width"
done
set -- $ran
[ $# -ge 2 ] || { echo "only one configuration runs here ($ran lanes): nothing to compare"; exit 77; }
first=$1
shift
compared=0
differ=0
for width in "$@"; do
    for f in "$work/w$first"/*.exr; do
        name=$(basename "$f")
        if cmp -s "$f" "$work/w$width/$name"; then
            echo "$name: $first and $width lanes identical"
        else
            echo "$name: $first and $width lanes DIFFER"
            differ=$((differ + 1))
        fi
        compared=$((compared + 1))
    done
done
[ "$compared" -gt 0 ] || { echo "no frames compared"; exit 1; }
[ "$differ" -eq 0 ] || { echo "$differ of $compared frames differ"; exit 1; }
echo "$compared frames identical"
