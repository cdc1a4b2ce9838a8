#!/usr/bin/env bash
# scripts/gpu_bench.sh — the issue-15 speed sweep on one GPU, in one call: builds lf_bench against
# the wheel's libtorch, then measures every inference switch one at a time (batch 1: matmul
# attention fp32 -> + TF32 -> + fused attention -> + CUDA graph -> fast bf16; batch 64: exact+TF32
# and fast) for the unguided sample and the guided variants, next to the PyTorch reference
# (scripts/bench_reference.py) on the same card. Writes JSON lines and Markdown tables to $OUT
# (default build-gpu/out). Needs LF_SHARED_DIR with data/stats/interhuman_262.
source "$(dirname "$0")/gpu_common.sh"
SAMPLES="${LF_BENCH_SAMPLES:-10}"; SAMPLES64="${LF_BENCH_SAMPLES64:-3}"
CARD="$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)"
echo "== card: $CARD; $(nproc) cores"
if [ ! -x "$B/apps/bench/lf_bench" ] || [ "${LF_REBUILD:-1}" = 1 ]; then
  lf_gpu_configure -DLF_BUILD_TESTS="${LF_BUILD_TESTS:-OFF}" || exit 1
  TARGETS=(lf_bench); [ "${LF_BUILD_TESTS:-OFF}" = ON ] && TARGETS+=(lf_inference_tests lf_pace_tests lf_adapter_tests lf_dist_tests)
  lf_gpu_build build_bench.log "${TARGETS[@]}" || exit 1
fi
if [ -x "$B/tests/experiment/lf_inference_tests" ] && [ "${LF_BENCH_TESTS:-1}" = 1 ]; then
  echo "== the CUDA tests of the inference modes and the graphed adapter"
  "$B/tests/experiment/lf_inference_tests" 2>&1 | grep -E "^\[  |Failure|Expected|Which|error|capture" | head -30
  "$B/tests/guidance/lf_adapter_tests" 2>&1 | grep -E "^\[  |Failure|Expected|Which|error|capture" | head -30
  echo "== c10d: $(grep -E '^-- lf: c10d' "$OUT/configure.log"); the process-group tests (NCCL: a world of one on cuda:0)"
  "$B/tests/dist/lf_dist_tests" 2>&1 | grep -E "^\[  |Failure|Expected|Which|error|Skipped" | head -30
fi
STATS="$LF_SHARED_DIR/data/stats/interhuman_262"
bench() {  # bench NAME FLAGS...
  local name=$1; shift
  echo "== $name: $*"
  timeout "${LF_BENCH_TIMEOUT:-150}" "$B/apps/bench/lf_bench" --device cuda --label "$CARD" --mean "$STATS/global_mean.npy" \
    --std "$STATS/global_std.npy" --sample-steps 50 --iters 10 --deviation 1 --markdown "$OUT/$name.md" "$@" | tee -a "$OUT/bench.jsonl"
  [ -f "$OUT/$name.md" ] && cat "$OUT/$name.md"
}
ALL=unguided,pace,adapter,both
# Most informative first (a call can be cut short): the shipped modes, then the one-at-a-time steps.
bench b1_fast_graph    --samples "$SAMPLES" --precision fast  --attention fused --cuda-graph 1 --variants $ALL --breakdown 1
bench b1_exact_graph   --samples "$SAMPLES" --precision exact --tf32 1 --attention fused  --cuda-graph 1 --variants $ALL
bench b1_fp32_matmul   --samples "$SAMPLES" --precision exact --tf32 0 --attention matmul --cuda-graph 0 --variants unguided,both
[ "${LF_GPU_QUICK:-0}" = 1 ] && exit 0  # little device time left: the shipped modes and the baseline only
bench b64_fast_graph   --samples "$SAMPLES64" --batch 64 --iters 3 --precision fast --attention fused --cuda-graph 1 --variants $ALL
timeout 100 "$PY" scripts/bench_reference.py --device cuda --sample-steps 50 --batch 1 --tf32 1 --samples 5 | tee -a "$OUT/reference.jsonl"
bench b1_tf32_matmul   --samples "$SAMPLES" --precision exact --tf32 1 --attention matmul --cuda-graph 0 --variants unguided
bench b1_tf32_sdpa     --samples "$SAMPLES" --precision exact --tf32 1 --attention fused  --cuda-graph 0 --variants unguided
bench b1_fp32_graph    --samples "$SAMPLES" --precision exact --tf32 0 --attention fused  --cuda-graph 1 --variants unguided,both
bench b1_fast_nograph  --samples "$SAMPLES" --precision fast  --attention fused --cuda-graph 0 --variants unguided
bench b64_exact_graph  --samples "$SAMPLES64" --batch 64 --iters 3 --precision exact --tf32 1 --attention fused --cuda-graph 1 --variants unguided,both
echo "== PyTorch reference (scripts/bench_reference.py, eager, same card)"
for args in "--batch 1 --tf32 0 --samples 5" "--batch 64 --tf32 1 --samples 2 --iters 3"; do
  timeout 150 "$PY" scripts/bench_reference.py --device cuda --sample-steps 50 $args | tee -a "$OUT/reference.jsonl"
done
