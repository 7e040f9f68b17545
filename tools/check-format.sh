#!/usr/bin/env bash
# Checks (or, with --fix, applies) the repository's .clang-format with clang-format 14, the
# version Debian 12 ships (other versions format some constructs differently).
#   tools/check-format.sh              check every C and C++ file smash owns; exit 1 naming each
#                                      file that differs, and the command that fixes it
#   tools/check-format.sh --fix        rewrite those files in place
#   tools/check-format.sh [--fix] FILE...   only these files
# The file set: every *.c, *.h, *.cpp and *.hpp file git tracks (all of them smash's own: the
# third-party code smash uses comes from Debian packages). Not C or C++, so not checked: the
# configure_file templates cmake/*.in (@VAR@ placeholders) and the Vulkan peer's GLSL shaders
# (bench/peer/vulkan/*.vert, *.frag, *.glsl). Code that clang-format 14 cannot lay out as
# written (C++20 requires-clauses, the DSL's `SmBeginShader(0); { ... } SmEndShader();` layout,
# tables) sits between `// clang-format off` and `// clang-format on` lines.
# CLANG_FORMAT overrides the program (default clang-format-14). Exit codes: 0 formatted (or
# fixed), 1 files differ, 2 bad usage, 77 no clang-format 14 (ctest counts the test as skipped).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
clang_format=${CLANG_FORMAT:-clang-format-14}
fix=0
files=()
for arg in "$@"; do
  case $arg in
    --fix) fix=1 ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    -*) echo "check-format.sh: unknown option '$arg'; use --fix or FILE..." >&2; exit 2 ;;
    *) files+=("$arg") ;;
  esac
done

if ! command -v "$clang_format" >/dev/null; then
  echo "check-format.sh: $clang_format not found; install it (apt-get install clang-format-14) or set CLANG_FORMAT" >&2
  exit 77
fi
version=$("$clang_format" --version)
if [[ $version != *"clang-format version 14."* ]]; then
  echo "check-format.sh: $clang_format is '$version', not clang-format 14, whose output .clang-format is" \
       "tuned for; install clang-format-14 or set CLANG_FORMAT to it" >&2
  exit 77
fi

if ((${#files[@]} == 0)); then
  cd "$root"
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    mapfile -t files < <(git ls-files -- '*.c' '*.h' '*.cpp' '*.hpp')
  else  # a source tree without git: the same set, build trees left out
    mapfile -t files < <(find . \( -name '.git' -o -name 'build*' -o -name out \) -prune -o -type f \
                              \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' \) -print |
                         sed 's|^\./||' | sort)
  fi
fi
for f in "${files[@]}"; do
  [[ -f $f ]] || { echo "check-format.sh: no file '$f'" >&2; exit 2; }
done
style=--style=file:$root/.clang-format

if ((fix)); then
  printf '%s\0' "${files[@]}" | xargs -0 -n 50 "$clang_format" "$style" -i
  echo "check-format.sh: formatted ${#files[@]} files with $clang_format"
  exit 0
fi

# --dry-run --Werror reports every place that differs as FILE:LINE:COL: error: ...; one line per file here.
rc=0
report=$(printf '%s\0' "${files[@]}" | xargs -0 -n 50 "$clang_format" "$style" --dry-run --Werror 2>&1) || rc=$?
failed=$(grep -E '^.+:[0-9]+:[0-9]+: error: code should be clang-formatted' <<<"$report" |
         awk -F: '!seen[$1]++ { first[$1] = $2; order[++n] = $1 }
                  { count[$1]++ }
                  END {
                    for (i = 1; i <= n; ++i) {
                      f = order[i]
                      printf "  %s (from line %s, %d %s)\n", f, first[f], count[f], count[f] == 1 ? "place" : "places"
                    }
                  }') || true
if ((rc != 0 && rc != 123)) || { ((rc == 123)) && [[ -z $failed ]]; }; then
  # clang-format itself failed (killed, or a .clang-format it cannot read), not a file
  echo "$report" | tail -20 >&2
  echo "check-format.sh: $clang_format failed (xargs exit code $rc)" >&2
  exit 1
fi
if [[ -z $failed ]]; then
  echo "check-format.sh: ${#files[@]} files formatted as .clang-format says"
  exit 0
fi
nfailed=$(wc -l <<<"$failed")
echo "check-format.sh: $nfailed of ${#files[@]} files are not formatted as .clang-format says:"
echo "$failed"
if ((nfailed <= 10)); then
  echo "Fix them (from $root) with: tools/check-format.sh --fix $(awk '{print $1}' <<<"$failed" | paste -sd ' ')"
else
  echo "Fix them (from $root) with: tools/check-format.sh --fix"
fi
echo "(a file's changes: $clang_format $style FILE | diff FILE -)"
exit 1
