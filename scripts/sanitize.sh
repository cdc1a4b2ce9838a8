#!/usr/bin/env bash
# scripts/sanitize.sh [ctest args] — the whole test suite under AddressSanitizer + UndefinedBehavior-
# Sanitizer (gcc, -fsanitize=address,undefined, LF_SANITIZE=ON) in build-asan/. Any report ends the
# test that made it (halt_on_error), so a clean run is "100% tests passed". Leak checking is off:
# libtorch keeps process-lifetime allocations. About 20 min to build on 2 cores, the tests run 2-3x
# slower than in a plain build. LF_SANITIZE_TARGETS="lf_io_tests lf_core_tests ..." builds only those
# test binaries (and what they link) and runs each directly: a quicker partial check.
set -uo pipefail
cd "$(dirname "$0")/.."
B=build-asan
mkdir -p "$B"
SHARED="${LF_SHARED_DIR:-$(cd ../shared 2>/dev/null && pwd)}"
echo "== lf sanitize: configuring $B (ASan + UBSan)"
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLF_SANITIZE=ON -DLF_TEST_TIMEOUT=1800 ${SHARED:+-DLF_SHARED_DIR="$SHARED"} \
  > "$B/configure.log" 2>&1 || { tail -20 "$B/configure.log"; exit 1; }
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
T0=$SECONDS
if [ -n "${LF_SANITIZE_TARGETS:-}" ]; then
  echo "== building $LF_SANITIZE_TARGETS (log: $B/build.log)"
  cmake --build "$B" -j"$(nproc)" --target $LF_SANITIZE_TARGETS > "$B/build.log" 2>&1 || { grep -E "error" -A3 "$B/build.log" | head -30; exit 1; }
  echo "== built in $((SECONDS - T0)) s; running them"
  status=0
  for t in $LF_SANITIZE_TARGETS; do
    bin=$(find "$B/tests" -name "$t" -type f -perm -u+x | head -1)
    [ -n "$bin" ] || { echo "$t: not found"; status=1; continue; }
    (cd "$(dirname "$0")/.." && "$bin" > "$B/$t.log" 2>&1); rc=$?
    echo "$t: exit $rc, $(grep -E '^\[  PASSED  \]|^\[  FAILED  \]' "$B/$t.log" | tr '\n' ' ')"
    grep -E "ERROR: AddressSanitizer|runtime error" "$B/$t.log" | head -3
    [ $rc -eq 0 ] || status=1
  done
  exit $status
fi
echo "== building (about 20 min on 2 cores; log: $B/build.log)"
cmake --build "$B" -j"$(nproc)" > "$B/build.log" 2>&1 || { grep -E "error" -A3 "$B/build.log" | head -30; exit 1; }
echo "== built in $((SECONDS - T0)) s; running the tests"
ctest --test-dir "$B" -j"$(nproc)" --output-on-failure --timeout 900 "$@" 2>&1 | tee "$B/ctest.log" | grep -E "tests passed|\(Failed\)|Not Run|Timeout|ERROR: AddressSanitizer|runtime error"
