#!/usr/bin/env bash
# scripts/sanitize.sh [ctest args] — the whole test suite under AddressSanitizer + UndefinedBehavior-
# Sanitizer (gcc, -fsanitize=address,undefined, LF_SANITIZE=ON) in build-asan/. Any report ends the
# test that made it (halt_on_error), so a clean run is "100% tests passed". Leak checking is off:
# libtorch keeps process-lifetime allocations. About 20 min to build on 2 cores, the tests run 2-3x
# slower than in a plain build.
set -uo pipefail
cd "$(dirname "$0")/.."
B=build-asan
mkdir -p "$B"
SHARED="${LF_SHARED_DIR:-$(cd ../shared 2>/dev/null && pwd)}"
echo "== lf sanitize: configuring $B (ASan + UBSan)"
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLF_SANITIZE=ON ${SHARED:+-DLF_SHARED_DIR="$SHARED"} \
  > "$B/configure.log" 2>&1 || { tail -20 "$B/configure.log"; exit 1; }
echo "== building (about 20 min on 2 cores; log: $B/build.log)"
T0=$SECONDS
cmake --build "$B" -j"$(nproc)" > "$B/build.log" 2>&1 || { grep -E "error" -A3 "$B/build.log" | head -30; exit 1; }
echo "== built in $((SECONDS - T0)) s; running the tests"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$B" -j"$(nproc)" --output-on-failure --timeout 900 "$@" 2>&1 | tee "$B/ctest.log" | grep -E "tests passed|\(Failed\)|Not Run|Timeout|ERROR: AddressSanitizer|runtime error"
