#!/usr/bin/env bash
# smash's one setup script, for a fresh Debian 12 machine (run as root) or an existing one.
#   bash setup.sh deps    install the Debian packages smash needs
#   bash setup.sh demo    deps + release build + render the phong scene to out/phong.exr and out/phong.png
#   bash setup.sh test    deps + release build + the whole test suite, then the sanitizer builds
#                         below (the README's second command; .ci/run runs it);
#                         SMASH_SANITIZERS=off skips the sanitizer builds (about 20 minutes on 2 cores)
#   bash setup.sh sanitize  deps + ASan+UBSan build of the ir, frontend, jit and pipeline suites and
#                           TSan build of the jit and pipeline suites (build-asan/, build-tsan/), run;
#                           any report fails
#   bash setup.sh bench   deps + the Vulkan peers' packages below + release build + a short bench/peer
#                         run (smash against llvmpipe, SwiftShader and lavapipe on the peer scene)
# BUILD_DIR (default: build) and JOBS (default: nproc) change where and how it builds.
set -euo pipefail
cd "$(dirname "$0")"
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}

packages=(
  g++ cmake make                    # the toolchain
  llvm-19-dev                       # LLVM: the kernel compiler (jit's backend plugin)
  libzstd-dev zlib1g-dev libedit-dev libcurl4-openssl-dev  # what LLVM's CMake package asks for
  libsleef-dev                      # vectorised 1-ULP and 3.5-ULP math for the kernels
  libglm-dev                        # host-side vector and matrix types for attributes
  libopenexr-dev                    # EXR output
  openexr                           # exrheader: the EXR convention tests read headers with OpenEXR's own tool
  gdb                               # the JIT debugger test breaks in a kernel by its name (SMASH_DEBUG_JIT)
  libpng-dev                        # PNG previews and PNG textures
  libosmesa6-dev                    # Mesa's llvmpipe, the peer in bench/peer (optional at build time)
  libmd-dev                         # SHA-256 (libmd) for the kernel cache's keys and the files' checksums
  pkg-config                        # the installed-package test builds a consumer from smash.pc's flags
  libgtest-dev libbenchmark-dev     # tests and benchmarks
  libtinygltf-dev                   # glTF 2.0 (.gltf, .glb) assets for smash-render (assets/)
  libtinyobjloader-dev              # OBJ + MTL assets for smash-render (assets/)
  libcli11-dev                      # CLI11: the command lines of smash-render, smash-farm, smash-cache
  libtbb-dev                        # oneTBB: the example of a host scheduler running smash's tiles (ContextOptions::executor)
  slurm-wlm munge                   # smash-farm's scheduler; the farm tests start a one-node cluster
  clang-format-14                   # tools/check-format.sh: the suite's Format.Tree test checks every file against .clang-format
)

# bench/peer's Vulkan peers, installed by `bench` only: optional at build time (without them CMake
# skips peer_vulkan and says so), and the suite never needs them.
bench_packages=(
  chromium-common                   # SwiftShader: Chromium's libvk_swiftshader.so and its ICD json
  mesa-vulkan-drivers               # lavapipe, Mesa's Vulkan llvmpipe: the cross-check of the Vulkan peer
  libvulkan-dev                     # the Vulkan loader and headers peer_vulkan is built against
  glslang-tools                     # glslangValidator: the peer scene's GLSL to SPIR-V at build time
)

# Installs those of the given packages that are missing.
deps() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup.sh: installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

# $1: extra configure options (the test build adds -DSMASH_WERROR=ON: warnings fail CI).
build() {
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${1:-} >/dev/null
  cmake --build "$build" -j "$jobs"
}

# One sanitizer build ($1: its folder, $2: SMASH_SANITIZE) of the suites of the given test labels
# ($3: folders under tests/, install for the installed package's test, pipeline-base for the
# pipeline suite on the baseline rasterizer), run with every report
# fatal. The examples and benchmarks are left out: they add build time, not code the suites do not
# already run. The fuzzer runs 500 of its 2 000 programs (about 7x slower sanitized).
# intercept_tls_get_addr=0: GCC 12's sanitizer runtime takes a dynamic TLS block whose start lies
# 16 bytes past a 4 KiB boundary for a pre-2.25 glibc header and reads its "size" from the words
# before it; LeakSanitizer's tracer then dies at exit ("Tracer caught signal 11", no leak reported).
# The JIT's LLVM backend is dlopen'ed and has thread_locals, so its blocks are dynamic: 3 of 577
# sanitized tests hit it in one run. Fixed upstream after GCC 13 / LLVM 16.
sanitized_suites() {
  local dir=$1 sanitize=$2 labels=$3
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSMASH_SANITIZE="$sanitize" \
        -DSMASH_BUILD_EXAMPLES=OFF -DSMASH_BUILD_BENCH=OFF >/dev/null
  local targets=()
  for label in ${labels//|/ }; do
    if compgen -G "tests/$label/*_test.cpp" >/dev/null; then targets+=("smash_${label}_tests"); fi
  done
  cmake --build "$dir" -j "$jobs" --target "${targets[@]}" smash_cache_child smash-cache
  local supp=$PWD/tests/sanitizers
  ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:allocator_may_return_null=1:intercept_tls_get_addr=0" \
  LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp" \
  SMASH_FUZZ_PROGRAMS=${SMASH_FUZZ_PROGRAMS:-500} \
    ctest --test-dir "$dir" --output-on-failure -j "$jobs" -L "^($labels)\$" --timeout 900
}

sanitize() {
  sanitized_suites build-asan address,undefined 'ir|frontend|kernel|jit|pipeline|pipeline-base|install'
  # Not pipeline-base under TSan: in that one process the signal tests' forked children get their
  # signals late (FileWrite.Sigterm*, TheFileSizeSignal*: 'signal handler spoils errno'); the
  # pipeline label runs each of those tests in a process of its own, where they pass.
  sanitized_suites build-tsan thread 'jit|pipeline'
}

case "${1:-}" in
  deps) deps "${packages[@]}" ;;
  demo) deps "${packages[@]}"; build; "$build/examples/smash-render" phong --out out/phong.exr --preview ;;
  test)
    deps "${packages[@]}"; build -DSMASH_WERROR=ON; ctest --test-dir "$build" --output-on-failure -j "$jobs"
    [[ ${SMASH_SANITIZERS:-on} == off ]] || sanitize ;;
  sanitize) deps "${packages[@]}"; sanitize ;;
  # 5 timed frames a row (bench/peer/README.md has the full runs): a few minutes on 2 cores.
  bench) deps "${packages[@]}" "${bench_packages[@]}"; build; "$build/bench/peer/peer" --frames 5 --warmup 1 ;;
  *) echo "usage: bash setup.sh deps|demo|test|sanitize|bench" >&2; exit 2 ;;
esac
