#!/usr/bin/env bash
# scripts/gpu_finetune_eval.sh — two back-to-back device calls on one warm machine that fine-tune
# variants of the built-in model's GPU recipe side by side and measure them held out, with the
# guidance's speed table in the first call's build:
#   PHASE=1 DEADLINE=560 bash scripts/gpu_finetune_eval.sh NAME:SETS ...   builds lf_cli + lf_bench and the
#            training set, runs the speed table (BENCH=0: none), then starts every variant from INIT
#            (scripts/gpu_train_variants.sh) until DEADLINE seconds after the start
#   PHASE=2 DEADLINE=560 bash scripts/gpu_finetune_eval.sh NAME:SETS ...   resumes them until about
#            DEADLINE - HELDOUT_S, then runs `lf heldout` on every variant at every CFG weight of CFGS
#            (in parallel, each given HELDOUT_S - 40 s), and puts the EMA weights (12 MiB parts) and one results.tar.gz (training
#            logs, held-out tables) in $OUT
# Carry .gpu_shared (bash scripts/make_gpu_shared.sh train) and .gpu_ckpt (INIT). Common settings as
# gpu_train_variants.sh (STEPS, SETS); MODEL_SETS = the variants' sizes for lf heldout (the GPU recipe).
# HELDOUT_S (default 200): six held-out runs side by side need more than 90 s on an H200: give them
# more, or fewer CFGS.
T0=$SECONDS
PHASE="${PHASE:-1}"; DEADLINE="${DEADLINE:-560}"; BENCH="${BENCH:-1}"
export LF_SHARED_DIR="${LF_SHARED_DIR:-$PWD/.gpu_shared}"
export INIT="${INIT:-.gpu_ckpt/init.pt}"
CFGS="${CFGS:-5 9.5}"; HELDOUT_S="${HELDOUT_S:-200}"
MODEL_SETS="${MODEL_SETS:-model.num_layers=4,model.latent_dim=192,model.ff_size=384}"
source scripts/gpu_common.sh
el() { echo "$((SECONDS - T0))"; }
LF="$B/apps/lf/lf"
if [ "$PHASE" = 1 ]; then
  nvidia-smi --query-gpu=name,memory.total --format=csv,noheader
  lf_gpu_configure -DLF_BUILD_TESTS=OFF || exit 1
  lf_gpu_build build.log lf_cli lf_bench || exit 1
  LF_TRAIN=0 bash scripts/gpu_train.sh || exit 1
  echo "== t=$(el)"
  if [ "$BENCH" = 1 ]; then
    STATS="$LF_SHARED_DIR/data/stats/interhuman_262"
    STEER=(--guidance "pace.window=[0.7,0.01]" --guidance pace.opt_steps=window --guidance "pace.steer_window=[0,0]"
           --guidance pace.steer_iters=2)   # configs/generate/builtin.yaml's guidance
    qb() {  # qb LABEL FLAGS...: one lf_bench line to bench.jsonl
      echo "== $1"; shift
      timeout 100 "$B/apps/bench/lf_bench" --device cuda --mean "$STATS/global_mean.npy" --std "$STATS/global_std.npy" \
        --sample-steps 50 --iters 3 --precision fast --attention fused --cuda-graph 1 "$@" | tee -a "$OUT/bench.jsonl"
    }
    qb "full size, batch 1, library defaults" --samples 10 --variants unguided,both
    qb "full size, batch 1, builtin.yaml's guidance" --samples 10 --variants unguided,pace,both "${STEER[@]}"
    qb "full size, batch 64, library defaults" --batch 64 --samples 3 --variants unguided,both
    qb "full size, batch 64, builtin.yaml's guidance" --batch 64 --samples 3 --variants both "${STEER[@]}"
    BI=(--model configs/model/builtin.yaml --checkpoint models/lf-mocap.pt --frames 150)
    qb "built-in model, batch 1, library defaults" "${BI[@]}" --samples 10 --variants unguided,both
    qb "built-in model, batch 1, builtin.yaml's guidance" "${BI[@]}" --samples 10 --variants unguided,both "${STEER[@]}"
    qb "built-in model, batch 64, builtin.yaml's guidance" "${BI[@]}" --batch 64 --samples 3 --variants unguided,both "${STEER[@]}"
    echo "== t=$(el)"
  fi
  TIME_S=$((DEADLINE - $(el) - 45)) bash scripts/gpu_train_variants.sh "$@"
  rm -rf "$OUT"/*/   # the weights come back after phase 2
  exit 0
fi
TIME_S=$((DEADLINE - $(el) - HELDOUT_S)) RESUME=1 bash scripts/gpu_train_variants.sh "$@" > "$OUT/train.txt" 2>&1
cat "$OUT/train.txt"
echo "== t=$(el): held out"
mkdir -p out/heldout_gpu
pids=()
for v in "$@"; do
  name="${v%%:*}"
  for w in $CFGS; do
    d="out/heldout_gpu/${name}_cfg$w"
    timeout $((HELDOUT_S - 40)) "$LF" heldout --config configs/eval/heldout_builtin.yaml --out "$d" --quiet \
      --set "set=[device=cuda,assets.checkpoint=out/variants/$name/final.ema.pt,$MODEL_SETS,diffusion.cfg_weight=$w]" \
      > "$d.txt" 2>&1 &
    pids+=($!)
  done
done
for p in "${pids[@]}"; do wait "$p"; done
echo "== t=$(el)"
for v in "$@"; do
  for w in $CFGS; do
    d="out/heldout_gpu/${v%%:*}_cfg$w"; echo "-- $d"
    cat "$d/table.md" 2>/dev/null || { echo "(no table: timed out or failed)"; tail -5 "$d.txt"; }
  done
done
files=()
for v in "$@"; do
  name="${v%%:*}"
  files+=("out/variants/$name/train_log.csv")
  [ -f "out/variants/$name/final.ema.pt" ] && split -b 12M -d "out/variants/$name/final.ema.pt" "$OUT/$name.ema.pt.part"
done
rm -rf "$OUT"/*/
tar czf "$OUT/results.tar.gz" "${files[@]}" out/heldout_gpu "$OUT/train.txt" 2>/dev/null
ls -l "$OUT"
