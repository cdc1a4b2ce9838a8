#!/usr/bin/env bash
# scripts/demo.sh — the README's main command. Installs missing Debian packages, builds lf (reusing
# build/), then generates configs/generate/builtin.yaml's caption ("one person walks forward
# energetically ahead and the other follows behind.") with the leader (person 1) steered along a
# 5.5 m S-curve at 1.1 m/s (configs/trajectories/walk/gentle/wide_s.csv) and the adapter on the
# follower, renders it, exports
# it, and (when ../shared is there) checks parity against the reference outputs. Weights: the
# built-in model models/lf-mocap.pt (trained with lf train on real mocap; it carries its own
# vocabulary and statistics, so no file from ../shared is needed — models/README.md).
# Outputs: out/demo/{motion.npy, joints.npy, report.json, config.yaml, trajectory_1.csv,
#   render.mp4, contact_sheet.png, person1.bvh, person2.bvh, pair.bvh, joints.json}.
# Pass --checkpoint FILE (a converted InterGen checkpoint) and --config configs/generate/intergen.yaml
# to generate with the released model instead.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
lf_install_deps
echo "demo: building lf (first time: about 10 min on 2 cores; later builds reuse build/)" >&2
lf_build build lf_cli >/dev/null

SHARED="${LF_SHARED_DIR:-../shared}"
GOLDEN="$SHARED/golden/intergen-tiny"
args=("$@")
# Default: the built-in model. Pass --config FILE --checkpoint FILE for converted InterGen weights.
[ ${#args[@]} -eq 0 ] && args=(--config configs/generate/builtin.yaml)
LF=./build/apps/lf/lf
# The built-in model: builtin.yaml's own caption and steered guidance; other weights: the caption below.
text=(); [ $# -gt 0 ] && text=(--text "Two people walk together, one leading the other.")
$LF generate "${args[@]}" "${text[@]}" \
  --trajectory configs/trajectories/walk/gentle/wide_s.csv --leader 1 --out out/demo
$LF render out/demo
$LF export out/demo --format bvh,json,npy --out out/demo
echo "demo: wrote $(ls out/demo | tr '\n' ' ')to out/demo/"
if [ -d "$GOLDEN" ]; then
  ./build/apps/lf/lf verify-reference "$GOLDEN"
fi
