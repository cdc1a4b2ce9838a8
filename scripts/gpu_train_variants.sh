#!/usr/bin/env bash
# scripts/gpu_train_variants.sh — fine-tunes several variants of the built-in model's recipe at once on
# one GPU (a small model leaves the card mostly idle, so two runs side by side each keep most of one
# run's step rate), all from the same archive, each until TIME_S seconds have passed; copies each
# EMA archive (in 12 MiB parts: cat NAME/final.ema.pt.part* > NAME.pt) and its log to $OUT/NAME/.
# Needs lf built (build-gpu) and the training set (data/lf-mocap), e.g. from an earlier call of
# scripts/gpu_train.sh on the same warm machine (LF_TRAIN=0 builds only those).
#   INIT=.gpu_ckpt/final.ema.pt TIME_S=520 STEPS=2500 bash scripts/gpu_train_variants.sh \
#     "more:" "fc10:loss.fc=300"        (NAME:--set pairs separated by spaces)
# The shared settings (SETS, default below) come first; a variant's own --set pairs override them.
#   INIT=        (empty) trains each variant from scratch (the config's learning rate and warm-up;
#                give SETS without the fine-tune's optim.* keys)
#                TIME_S counts from each run's first step: on a fresh machine two from-scratch runs after
#                the build and the training set had not written final.pt 230 s after they started with
#                TIME_S=137, so the call ended with nothing to resume; leave 150 s or more.
#   RESUME=1     continues each variant from its own out/variants/NAME/final.pt (else its newest
#                ckpt_<step>.pt) of an earlier call on the same warm machine, to the same STEPS (the
#                cosine schedule runs on across calls)
source "$(dirname "$0")/gpu_common.sh"
INIT="${INIT-}"; RESUME="${RESUME:-0}"
TIME_S="${TIME_S:-520}"; STEPS="${STEPS:-2500}"
SETS="${SETS:-batch_size=128 amp=true tf32=true data_workers=6 optim.lr=0.0002 optim.warmup_steps=100 val_every=500 checkpoint_every=500 log_every=50}"
LF="$B/apps/lf/lf"
[ -x "$LF" ] && [ -d data/lf-mocap ] || { echo "gpu_train_variants.sh: build lf and data/lf-mocap first"; exit 1; }
[ -z "$INIT" ] || [ -f "$INIT" ] || { echo "gpu_train_variants.sh: INIT $INIT is missing"; exit 1; }
pids=(); names=()
for v in "$@"; do
  name="${v%%:*}"; own="${v#*:}"
  sets=(--set "steps=$STEPS" --set "time_limit_s=$TIME_S")
  if [ "$RESUME" = 1 ]; then
    # final.pt, else the newest ckpt_<step>.pt (a call that ended mid-run leaves those: give SETS a
    # checkpoint_every that writes some within a call).
    from="out/variants/$name/final.pt"
    [ -f "$from" ] || from="$(ls -1 out/variants/$name/ckpt_*.pt 2>/dev/null | grep -v -e '\.ema\.pt$' -e '\.optim\.pt$' | sort -V | tail -1)"
    [ -n "$from" ] && [ -f "$from" ] || { echo "gpu_train_variants.sh: RESUME=1 but out/variants/$name has no final.pt or ckpt_<step>.pt"; exit 1; }
    echo "== $name: resuming $from"
    sets+=(--set "resume=$from")
  elif [ -n "$INIT" ]; then sets+=(--set "init_checkpoint=$INIT"); fi
  for s in $SETS $own; do sets+=(--set "$s"); done
  mkdir -p "out/variants/$name"
  "$LF" train --config configs/train/builtin.yaml --out "out/variants/$name" --quiet "${sets[@]}" \
    > "out/variants/$name/stdout.txt" 2>&1 &
  pids+=($!); names+=("$name")
  echo "== $name: ${sets[*]}"
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}"; rc=$?
  name="${names[$i]}"; d="out/variants/$name"
  echo "== $name: exit $rc; $(tail -1 $d/train_log.csv)"; tail -3 "$d/stdout.txt"
  mkdir -p "$OUT/$name"
  cp "$d/train_log.csv" "$OUT/$name/" 2>/dev/null
  [ -f "$d/final.ema.pt" ] && { split -b 12M -d "$d/final.ema.pt" "$OUT/$name/final.ema.pt.part"; sha256sum "$d/final.ema.pt"; }
done
