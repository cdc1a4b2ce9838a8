#!/usr/bin/env bash
# scripts/eval_builtin.sh — every number of the built-in model in docs/training.md, docs/guidance.md
# and models/README.md: the training set, the held-out comparison (text only vs the held-out clips),
# the guidance tables on the walking paths (leader 1, leader 2, the parts, the adapter on collisions).
# Needs ../shared/data (the training set is built from it) and a build (bash scripts/test.sh).
# About 20 min on a 2-core CPU (heldout 5, the four ablations 4 + 3 + 3 + 6); results under out/eval_builtin/.
set -euo pipefail
cd "$(dirname "$0")/.."
LF=./build/apps/lf/lf
OUT=out/eval_builtin
mkdir -p "$OUT"
[ -d data/lf-mocap ] || $LF dataset --config configs/data/lf_mocap.yaml --out data/lf-mocap --quiet
$LF heldout --config configs/eval/heldout_builtin.yaml --out "$OUT/heldout" --quiet
for c in walk_guidance_leader1 walk_guidance_leader2 walk_guidance_collision walk_guidance_ablation; do
  $LF ablate --config configs/ablate/$c.yaml --out "$OUT/$c" --quiet
done
for f in "$OUT"/heldout/table.md "$OUT"/walk_*/results.md; do echo "== $f"; cat "$f"; done
