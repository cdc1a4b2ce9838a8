#!/usr/bin/env bash
# scripts/gpu_session.sh — one device call for a short lease: builds lf (CUDA), trains the built-in
# model (configs/train/builtin.yaml) so that it ends DEADLINE seconds after the start, copies its EMA
# weights to $OUT, then times the shipped inference modes until the call ends. A 60-step smoke run
# measures the step rate (bf16 autocast, else fp32 + TF32) and sets `steps` from it, so the cosine
# schedule ends with the time. Needs LF_SHARED_DIR with data/ (default .gpu_shared). Run as
#   DEADLINE=300 bash scripts/gpu_session.sh      (device call, carry [".gpu_shared"])
# At most 8 files come back from $OUT: build.log, train_log.csv, config.yaml, the weights, bench.*.
# TRAIN=0: only the build and the speed table (no training). BLOCKS=1: lf_bench_blocks first.
# Training across two back-to-back calls on one warm machine (build, data and checkpoint kept):
#   TRAIN_TOTAL_S=900 DEADLINE=560 BENCH=0 bash scripts/gpu_session.sh   (steps for 900 s of training)
#   RESUME=1 DEADLINE=560 bash scripts/gpu_session.sh                     (continues final.pt to them)
T0=$SECONDS
DEADLINE="${DEADLINE:-270}"        # seconds after start by which training has finished
RESUME="${RESUME:-0}"; BENCH="${BENCH:-1}"; TRAIN="${TRAIN:-1}"
export LF_SHARED_DIR="${LF_SHARED_DIR:-$PWD/.gpu_shared}"
source scripts/gpu_common.sh
el() { echo "$((SECONDS - T0))"; }
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader
echo "== $(nproc) cores; t=$(el)"
lf_gpu_configure -DLF_BUILD_TESTS=OFF || exit 1
rm -f "$OUT/configure.log"
TARGETS=(lf_bench); [ "$TRAIN" = 0 ] || TARGETS+=(lf_cli); [ "${BLOCKS:-0}" = 1 ] && TARGETS+=(lf_bench_blocks)
lf_gpu_build build.log "${TARGETS[@]}" || exit 1
echo "== t=$(el)"
if [ "$TRAIN" = 0 ]; then :
elif [ "$RESUME" = 1 ] && [ -f out/train/builtin/final.pt ] && [ -f out/train/builtin/session.env ]; then
  source out/train/builtin/session.env   # AMP, STEPS of the first call
  LEFT=$((DEADLINE - $(el) - 20))
  echo "== t=$(el): resuming $(tail -1 out/train/builtin/train_log.csv | cut -d, -f1) -> $STEPS steps, $LEFT s, amp=$AMP"
  LF_COPY_MODEL=0 LF_TRAIN_SETS="resume=out/train/builtin/final.pt steps=$STEPS time_limit_s=$LEFT batch_size=128 amp=$AMP val_every=1000 checkpoint_every=100000" \
    bash scripts/gpu_train.sh 2>&1 | tail -8
else
# Smoke run: measures the step rate (dataset built here by gpu_train.sh the first time).
SMOKE="steps=60 log_every=20 val_every=100000 checkpoint_every=100000 batch_size=128 amp=true"
if ! LF_COPY_MODEL=0 LF_TRAIN_SETS="$SMOKE" bash scripts/gpu_train.sh > /tmp/train_smoke.txt 2>&1; then
  tail -25 /tmp/train_smoke.txt; echo "== amp smoke failed; fp32 + TF32"
  AMP=false
  SMOKE="${SMOKE/amp=true/amp=false}"
  LF_COPY_MODEL=0 LF_TRAIN_SETS="$SMOKE" bash scripts/gpu_train.sh > /tmp/train_smoke.txt 2>&1 || { tail -20 /tmp/train_smoke.txt; exit 1; }
else AMP=true; fi
cat /tmp/train_smoke.txt
# rate from the last two log rows (steps, elapsed_s are columns 1 and last)
RATE=$(tail -2 out/train/builtin/train_log.csv | awk -F, 'NR==1{s=$1;e=$NF} NR==2{print ($1-s)/($NF-e)}')
LEFT=$((DEADLINE - $(el) - 20))
TOTAL="${TRAIN_TOTAL_S:-$LEFT}"
STEPS=$(awk -v r="$RATE" -v l="$TOTAL" 'BEGIN{print int(r*l*0.92)}')
echo "== t=$(el): rate $RATE steps/s, $LEFT s left of $TOTAL s -> $STEPS steps, amp=$AMP"
[ "$STEPS" -lt 300 ] && { echo "too few steps"; exit 1; }
echo "AMP=$AMP STEPS=$STEPS" > out/train/builtin/session.env
LF_COPY_MODEL=0 LF_TRAIN_SETS="steps=$STEPS time_limit_s=$LEFT batch_size=128 amp=$AMP val_every=1000 checkpoint_every=100000" \
  bash scripts/gpu_train.sh 2>&1 | tail -8
fi
if [ "$TRAIN" != 0 ]; then
M=out/train/builtin/final.ema.pt; if [ "$(stat -c %s $M)" -lt 16000000 ]; then cp $M "$OUT/final.ema.pt"; else split -b 12M -d $M "$OUT/final.ema.pt.part"; fi; sha256sum $M; cat out/train/builtin/config.yaml | head -80
ls -l "$OUT"
echo "== trained; t=$(el)"
fi
[ "$BENCH" = 1 ] || exit 0
if [ "${BLOCKS:-0}" = 1 ]; then  # the block stack, general vs pair form (apps/bench/blocks.cpp)
  for a in "--batch 64 --precision fast" "--batch 16 --precision fast" "--batch 1 --precision fast" "--batch 64 --precision exact --tf32 1"; do
    timeout 60 "$B/apps/bench/lf_bench_blocks" --device cuda --iters 10 --attention fused $a | tee -a "$OUT/blocks.txt"
  done
  echo "== t=$(el)"
fi
STATS="$LF_SHARED_DIR/data/stats/interhuman_262"
CARD="$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1)"
qbench() {  # qbench MD FLAGS...   (QB_TIMEOUT seconds, default 45)
  local md=$1; shift
  timeout "${QB_TIMEOUT:-45}" "$B/apps/bench/lf_bench" --device cuda --label "$CARD" --mean "$STATS/global_mean.npy" --std "$STATS/global_std.npy" \
    --sample-steps 50 --iters 3 --markdown "$OUT/$md" "$@" | tee -a "$OUT/bench.jsonl"
  [ -f "$OUT/$md" ] && cat "$OUT/$md"
}
# Batch 1: median of 10 samples, every variant, the per-term breakdown.
QB_TIMEOUT=90 qbench bench_fast.md --samples 10 --precision fast --attention fused --cuda-graph 1 --variants unguided,pace,adapter,both --breakdown 1
echo "== t=$(el)"
QB_TIMEOUT=60 qbench bench_exact.md --samples 10 --precision exact --tf32 1 --attention fused --cuda-graph 1 --variants unguided,both
echo "== t=$(el)"
# Batch 64: --samples counts timed runs of the whole batch (3 + a warm-up); its table is appended
# to bench_fast.md (the files that come back are few).
QB_TIMEOUT=120 qbench bench_b64.md --batch 64 --samples 3 --iters 1 --precision fast --attention fused --cuda-graph 1 --variants unguided,both
[ -f "$OUT/bench_b64.md" ] && { cat "$OUT/bench_b64.md" >> "$OUT/bench_fast.md"; rm -f "$OUT/bench_b64.md"; }
echo "== t=$(el)"
# The PyTorch reference on the same card (TF32, eager), batch 1 and 64.
if [ "${REFERENCE:-1}" = 1 ]; then
  for args in "--batch 1 --samples 5" "--batch 64 --samples 2"; do
    timeout 90 "$PY" scripts/bench_reference.py --device cuda --sample-steps 50 --tf32 1 $args | tee -a "$OUT/bench.jsonl"
  done
  echo "== t=$(el)"
fi
