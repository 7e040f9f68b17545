#!/bin/sh
# tools/check-format.sh on files of its own: it fails naming a file that is not formatted (and
# not one that is) with the command that fixes it, and after that command it passes.
# $1: tools/check-format.sh, $2: a scratch directory. Exit 77 (skipped) without clang-format 14.
set -eu
check=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
printf 'int twice(int x) { return 2 * x; }\n' >"$dir/formatted.cpp"
printf 'int  twice( int x ) {\nreturn 2*x;\n}\n' >"$dir/unformatted.cpp"
fail() { echo "check_test.sh: $*" >&2; exit 1; }

rc=0
out=$(bash "$check" "$dir/formatted.cpp" "$dir/unformatted.cpp" 2>&1) || rc=$?
[ "$rc" -ne 77 ] || { echo "$out"; exit 77; }
echo "$out"
[ "$rc" -eq 1 ] || fail "exit code $rc for an unformatted file, not 1"
echo "$out" | grep -q "^  $dir/unformatted.cpp (from line 1," || fail "the unformatted file is not named"
if echo "$out" | grep -q "^  $dir/formatted.cpp "; then fail "the formatted file is named"; fi
echo "$out" | grep -q -- "--fix $dir/unformatted.cpp" || fail "no command that fixes it"

bash "$check" --fix "$dir/unformatted.cpp"
fixed=$(cat "$dir/unformatted.cpp")
[ "$fixed" = "int twice(int x) { return 2 * x; }" ] || fail "--fix wrote: $fixed"
bash "$check" "$dir/formatted.cpp" "$dir/unformatted.cpp" || fail "still failing after --fix"
