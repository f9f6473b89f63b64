#!/usr/bin/env bash
# The project's set-up entry point (README's two commands):
#   tools/setup.sh demo   install what is missing, build, run the showcase scene into out/
#                         (recording, summary, video and still)
#   tools/setup.sh test   install what is missing, check the format (tools/check_format.sh),
#                         build, run every test (unit, conformance, golden, the conformance
#                         kit's leak check under AddressSanitizer, and the kernel's tests under
#                         ThreadSanitizer)
# Works on a fresh Debian 12 machine as root. Idempotent; the build is incremental (ccache).
set -euo pipefail

mode=${1:-}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)
# clones in other folders share the compiler cache
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1

build() {
  local preset=$1
  shift
  echo "== configure and build ($preset)"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs" "$@"
}

case "$mode" in
  demo)
    bash tools/install_deps.sh
    build release
    mkdir -p out
    echo "== run scenes/showcase.py"
    build/release/bin/choreo run scenes/showcase.py --record out/showcase.chrec --every 10 \
      --summary out/showcase_summary.json --render out/showcase.mp4 --still out/showcase.png \
      --size 1280x720 --fps 24 --speed 8
    echo "== outputs"
    ls -l out/showcase.chrec out/showcase_summary.json out/showcase.mp4 out/showcase.png
    ;;
  test)
    bash tools/install_deps.sh
    echo "== format check (clang-format)"
    bash tools/check_format.sh
    build release
    echo "== tests (release: unit, conformance, golden)"
    ctest --preset all
    if [ "${CHOREO_SKIP_ASAN:-0}" != "1" ]; then
      # the kit's 100 create/destroy cycles, leak-checked: only what that needs is built
      build asan --target choreo_app choreo_plugins faulty
      echo "== conformance under AddressSanitizer + LeakSanitizer"
      ctest --test-dir build/asan -L conformance --output-on-failure -j"$jobs"
    fi
    if [ "${CHOREO_SKIP_TSAN:-0}" != "1" ]; then
      # the kernel's own tests (world, controller waves, guards, loader, recorder): their plugins
      # come with the target
      build tsan --target choreo_kernel_tests
      echo "== kernel tests under ThreadSanitizer"
      TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
        ctest --test-dir build/tsan -R '^core\.' --output-on-failure -j"$jobs"
    fi
    ;;
  *)
    echo "usage: tools/setup.sh demo|test" >&2
    exit 2
    ;;
esac
