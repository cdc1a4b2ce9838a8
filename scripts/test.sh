#!/usr/bin/env bash
# scripts/test.sh — builds lf and runs the whole test suite (the README's test command; .ci/run
# calls exactly this). Installs missing Debian packages first and reuses an existing build/.
# Without the shared folder (../shared, or LF_SHARED_DIR) it runs every test that needs no external
# data and ends by listing what it skipped; under CI (CI=true) a missing shared folder is a failure.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
lf_install_deps
SHARED="${LF_SHARED_DIR:-../shared}"
if [ ! -d "$SHARED" ] && [ -n "${CI:-}" ] && [ "${CI}" != false ] && [ "${CI}" != 0 ]; then
  echo "test.sh: CI: the shared folder is missing (expected at $SHARED; set LF_SHARED_DIR)" >&2
  exit 1
fi
[ -d build ] || echo "test.sh: building lf and its tests (first time: about 10 min on 2 cores)" >&2
lf_build build
jobs="$(nproc 2>/dev/null || echo 2)"
if [ -d "$SHARED" ]; then
  ctest --test-dir build --output-on-failure -j"$jobs"
  exit
fi
# No shared folder: the golden / data labels read it; the unit tests that do skip themselves.
echo "test.sh: no shared folder at $SHARED: running the tests that need no external data" >&2
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
rc=0
LF_SHARED_DIR="$SHARED" ctest --test-dir build --output-on-failure -j"$jobs" -LE "golden|data" | tee "$log" || rc=$?
echo
echo "test.sh: skipped, they need the shared folder (set LF_SHARED_DIR=/path/to/shared, or put it at $SHARED):"
ctest --test-dir build -N -L "golden|data" | sed -n 's/^ *Test *#[0-9]*: /  /p'
echo "test.sh: tests that skipped themselves (the shared folder missing, or not applicable to this build):"
grep -E "^[[:space:]]*[0-9]+ - .*\(Skipped\)" "$log" | sed -E 's/^[[:space:]]*[0-9]+ - /  /' || true
exit "$rc"
