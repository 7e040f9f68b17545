#!/usr/bin/env bash
# smash's one setup script, for a fresh Debian 12 machine (run as root) or an existing one.
#   bash setup.sh deps    install the Debian packages smash needs
#   bash setup.sh demo    deps + release build + render the phong scene to out/phong.exr and out/phong.png
#   bash setup.sh test    deps + release build + the whole test suite (the README's second command)
# BUILD_DIR (default: build) and JOBS (default: nproc) change where and how it builds.
set -euo pipefail
cd "$(dirname "$0")"
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}

packages=(
  g++ cmake make                    # the toolchain
  llvm-19-dev                       # LLVM ORC LLJIT: the kernel compiler
  libzstd-dev zlib1g-dev libedit-dev libcurl4-openssl-dev  # what LLVM's CMake package asks for
  libsleef-dev                      # vectorised 1-ULP and 3.5-ULP math for the kernels
  libglm-dev                        # host-side vector and matrix types for attributes
  libopenexr-dev                    # EXR output
  libpng-dev                        # PNG previews and PNG textures
  libosmesa6-dev                    # Mesa's llvmpipe, the peer in bench/peer (optional at build time)
  libssl-dev                        # SHA-256 (OpenSSL) for the kernel cache's keys and entry checksums
  libgtest-dev libbenchmark-dev     # tests and benchmarks
)

deps() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup.sh: installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

build() {
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j "$jobs"
}

case "${1:-}" in
  deps) deps ;;
  demo) deps; build; "$build/examples/smash-render" phong --out out/phong.exr --preview ;;
  test) deps; build; ctest --test-dir "$build" --output-on-failure -j "$jobs" ;;
  *) echo "usage: bash setup.sh deps|demo|test" >&2; exit 2 ;;
esac
