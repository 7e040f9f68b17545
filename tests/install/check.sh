#!/bin/sh
# The installed package as its users meet it, one check per call (tests/CMakeLists.txt runs each):
#   check.sh install    PREFIX BUILD_DIR                   cmake --install into an empty PREFIX
#   check.sh cmake      PREFIX VERSION SOURCE_DIR WORK_DIR  a consumer by find_package(smash CONFIG)
#   check.sh pkgconfig  PREFIX VERSION SOURCE_DIR WORK_DIR CXX LIBDIR   the same consumer by pkg-config
#   check.sh tools      PREFIX VERSION SOVERSION LIBDIR TOOL...         bin/TOOL --version, SONAMEs,
#                                                                       the OpenEXR plugin, a frame
# The consumer writes and reads back an EXR (through the installed OpenEXR plugin) and links no
# OpenEXR library, nor does any installed tool: OpenEXR is the plugin's alone.
set -eu
fail() { echo "check.sh $step: $*" >&2; exit 1; }
# No OpenEXR library in FILE's DT_NEEDED (directly or through the libraries it needs).
no_openexr() {
  if env -u LD_LIBRARY_PATH ldd "$1" | grep -E 'lib(OpenEXR|Imath|Iex|IlmThread)'; then
    fail "$1 links OpenEXR, which only the OpenEXR plugin may"
  fi
}
step=$1
prefix=$2
case "$step" in
install)
  rm -rf "$prefix"
  "${CMAKE:-cmake}" --install "$3" --prefix "$prefix" >/dev/null ;;
cmake)
  version=$3 source=$4 work=$5
  rm -rf "$work"
  "${CMAKE:-cmake}" -S "$source" -B "$work" -DCMAKE_PREFIX_PATH="$prefix" -DEXPECTED_VERSION="$version" >/dev/null
  "${CMAKE:-cmake}" --build "$work" >/dev/null
  no_openexr "$work/consumer"
  "$work/consumer" "$work/consumer.exr" ;;
pkgconfig)
  version=$3 source=$4 work=$5 cxx=$6 libdir=$7
  export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
  got=$(pkg-config --modversion smash) || fail "pkg-config does not find smash.pc in $PKG_CONFIG_PATH"
  [ "$got" = "$version" ] || fail "smash.pc says version '$got', the build '$version'"
  # The paths are found from the .pc file's own place: they must lead into this prefix.
  [ "$(cd "$(pkg-config --variable=libdir smash)" && pwd -P)" = "$(cd "$prefix/$libdir" && pwd -P)" ] ||
    fail "libdir $(pkg-config --variable=libdir smash) is not $prefix/$libdir"
  rm -rf "$work" && mkdir -p "$work"
  # shellcheck disable=SC2046  # pkg-config's words are separate flags
  "$cxx" -std=c++20 -DEXPECTED_VERSION="\"$version\"" "$source/consumer.cpp" -o "$work/consumer" \
    $(pkg-config --cflags --libs smash) -Wl,-rpath,"$(pkg-config --variable=libdir smash)"
  no_openexr "$work/consumer"
  "$work/consumer" "$work/consumer.exr" ;;
tools)
  version=$3 soversion=$4 libdir=$5
  shift 5
  for tool in "$@"; do
    [ -x "$prefix/bin/$tool" ] || fail "$tool is not installed in $prefix/bin"
    # Run from the prefix with no library path: its RPATH must find the installed libraries.
    out=$(env -u LD_LIBRARY_PATH "$prefix/bin/$tool" --version) || fail "$tool --version failed"
    [ "$out" = "$tool $version" ] || fail "$tool --version printed '$out', expected '$tool $version'"
    want=$(cd "$prefix/$libdir" && pwd -P)
    libs=$(env -u LD_LIBRARY_PATH ldd "$prefix/bin/$tool" | awk '/libsmash_/ { print $3 }')
    [ -n "$libs" ] || fail "$tool links no smash shared library"
    for l in $libs; do
      [ "$(dirname "$(readlink -f "$l")")" = "$want" ] || fail "$tool loads $l, not the one in $want"
    done
    no_openexr "$prefix/bin/$tool"
  done
  # The plugins beside the shared libraries; an installed smash-render's frame goes through both
  # (a kernel cache of its own: the LLVM backend compiles the kernels).
  for plugin in libsmash_jit_llvm.so libsmash_exr.so; do
    [ -f "$prefix/$libdir/$plugin" ] || fail "no $prefix/$libdir/$plugin"
  done
  if [ -x "$prefix/bin/smash-render" ]; then
    frame_dir=$prefix/render-check
    rm -rf "$frame_dir" && mkdir -p "$frame_dir"
    env -u LD_LIBRARY_PATH SMASH_CACHE_DIR="$frame_dir/cache" "$prefix/bin/smash-render" phong --width 64 --height 48 \
      --out "$frame_dir/frame.exr" >/dev/null || fail "the installed smash-render cannot render a frame"
    [ -s "$frame_dir/frame.exr" ] || fail "the installed smash-render wrote no $frame_dir/frame.exr"
  fi
  for name in smash_ir smash_jit; do
    lib="$prefix/$libdir/lib$name.so"
    [ -f "$lib.$version" ] || fail "no $lib.$version"
    soname=$(readelf -d "$lib.$version" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
    [ "$soname" = "lib$name.so.$soversion" ] || fail "lib$name's SONAME is '$soname', expected lib$name.so.$soversion"
    [ "$(readlink "$lib")" = "lib$name.so.$soversion" ] || fail "$lib does not link to lib$name.so.$soversion"
    [ "$(readlink "$lib.$soversion")" = "lib$name.so.$version" ] || fail "$lib.$soversion does not link to lib$name.so.$version"
  done ;;
*) fail "unknown step" ;;
esac
