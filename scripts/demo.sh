#!/usr/bin/env bash
# scripts/demo.sh — the README's main command. Installs missing Debian packages, builds lf (reusing
# build/), then runs the best demo that exists today: a text-to-motion generation with the
# golden tiny InterGen weights (random weights produced by the reference code, converted once with
# scripts/convert_intergen.py), followed by the parity check against the reference outputs.
# Outputs: out/demo/{motion.npy, joints.npy, report.json, config.yaml}.
# Pass --checkpoint FILE (a converted InterGen checkpoint) and --config configs/generate/intergen.yaml
# to generate with the released model instead.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
lf_install_deps
lf_build build lf_cli >/dev/null

SHARED="${LF_SHARED_DIR:-../shared}"
GOLDEN="$SHARED/golden/intergen-tiny"
args=("$@")
if [ ${#args[@]} -eq 0 ]; then
  [ -f "$GOLDEN/checkpoint.ckpt" ] || { echo "demo: $GOLDEN/checkpoint.ckpt not found (set LF_SHARED_DIR, or pass --checkpoint FILE --config FILE)" >&2; exit 2; }
  mkdir -p out
  [ -f out/intergen-tiny.pt ] || "$(lf_python)" scripts/convert_intergen.py "$GOLDEN/checkpoint.ckpt" out/intergen-tiny.pt
  args=(--config configs/generate/tiny.yaml --checkpoint out/intergen-tiny.pt)
fi
./build/apps/lf/lf generate "${args[@]}" --text "Two people are dancing together." --out out/demo
echo "demo: wrote $(ls out/demo | tr '\n' ' ')to out/demo/"
if [ -d "$GOLDEN" ]; then
  ./build/apps/lf/lf verify-reference "$GOLDEN"
fi
