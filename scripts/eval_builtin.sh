#!/usr/bin/env bash
# scripts/eval_builtin.sh — every number of the built-in model in docs/training.md, docs/guidance.md
# and models/README.md: the training set, the held-out comparison (text only vs the held-out clips),
# the guidance tables on the walking paths (leader 1, leader 2, the parts, the adapter on collisions;
# builtin.yaml's steered guidance on the gentle paths: walk_steered_*).
# Needs ../shared/data (the training set is built from it) and a build (bash scripts/test.sh).
# About 160 min on a 2-core CPU (the steered tables 3 + 3 + 4 + 12 + 2 + 6 + 8, heldout 5, the ablations 4 + 3 + 3 + 6 + 2 + 1, steering 25 + 5 + 6, the
# turn term and the skeleton weight 4 + 9 + 12 + 12 + 5, the floor term 12, the turn term's jitter 10, the velocities 5); results
# under OUT.
#   bash scripts/eval_builtin.sh [CHECKPOINT [OUT [TABLES...]]]
# CHECKPOINT (default: the built-in models/lf-mocap.pt) is another archive of the built-in sizes, e.g.
# a candidate from lf train; OUT defaults to out/eval_builtin; TABLES picks some of heldout
# walk_guidance_leader1 walk_guidance_leader2 walk_guidance_collision walk_guidance_ablation
# walk_guidance_pace walk_guidance_pace_parts walk_guidance_steer walk_guidance_steer_full walk_guidance_steer_cost
# walk_guidance_turn walk_guidance_turn_bones walk_guidance_turn_bones_leader1 walk_guidance_turn_bones_leader2
# walk_guidance_body_last_step walk_guidance_floor walk_guidance_turn_jitter walk_guidance_velocity walk_guidance_adapter_cost
# walk_steered_leader1 walk_steered_leader2 walk_steered_collision walk_steered_variants walk_steered_caption walk_steered_tight
# walk_steered_late.
set -euo pipefail
cd "$(dirname "$0")/.."
LF="${LF:-./build/apps/lf/lf}"
CKPT="${1:-}"
OUT="${2:-out/eval_builtin}"
shift $(( $# > 2 ? 2 : $# ))
TABLES=("$@")
[ ${#TABLES[@]} -gt 0 ] || TABLES=(walk_steered_leader1 walk_steered_leader2 walk_steered_collision walk_steered_variants
  walk_steered_caption walk_steered_tight walk_steered_late heldout walk_guidance_leader1 walk_guidance_leader2 walk_guidance_collision walk_guidance_ablation
  walk_guidance_pace walk_guidance_pace_parts walk_guidance_steer walk_guidance_steer_full walk_guidance_steer_cost
  walk_guidance_turn walk_guidance_turn_bones walk_guidance_turn_bones_leader1 walk_guidance_turn_bones_leader2
  walk_guidance_body_last_step walk_guidance_floor walk_guidance_turn_jitter walk_guidance_velocity walk_guidance_adapter_cost)
mkdir -p "$OUT/configs"
[ -d data/lf-mocap ] || $LF dataset --config configs/data/lf_mocap.yaml --out data/lf-mocap --quiet
# LF_MODEL_SETS: the candidate's sizes where they differ from configs/generate/builtin.yaml, e.g.
#   LF_MODEL_SETS="model.num_layers=4 model.latent_dim=192 model.ff_size=384" (the GPU recipe)
# config_for SRC: SRC itself, or a copy in $OUT/configs whose overrides also name CHECKPOINT (and
# LF_MODEL_SETS).
config_for() {
  local src=$1 dst="$OUT/configs/$(basename "$1")" lines
  [ -z "$CKPT" ] && { echo "$src"; return; }
  lines="  - assets.checkpoint=$CKPT"
  for s in ${LF_MODEL_SETS:-}; do lines="$lines\n  - $s"; done
  if grep -q '^set:' "$src"; then
    sed "s|^set:|set:\n$lines|" "$src" > "$dst"
  else
    { cat "$src"; printf "set:\n$lines\n"; } > "$dst"
  fi
  echo "$dst"
}
for t in "${TABLES[@]}"; do
  if [ "$t" = heldout ]; then
    $LF heldout --config "$(config_for configs/eval/heldout_builtin.yaml)" --out "$OUT/heldout" --quiet
  else
    $LF ablate --config "$(config_for configs/ablate/$t.yaml)" --out "$OUT/$t" --quiet
  fi
done
for f in "$OUT"/heldout/table.md "$OUT"/walk_*/results.md; do [ -f "$f" ] && { echo "== $f"; cat "$f"; }; done
exit 0
