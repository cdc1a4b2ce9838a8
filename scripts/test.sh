#!/usr/bin/env bash
# scripts/test.sh — builds lf and runs the whole test suite (the README's test command; .ci/run
# calls exactly this). Installs missing Debian packages first and reuses an existing build/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
lf_install_deps
lf_build build
ctest --test-dir build --output-on-failure -j"$(nproc 2>/dev/null || echo 2)"
