#!/usr/bin/env bash
# scripts/gpu_kernels.sh — lf's CUDA kernels (inference.kernels, lf/kernels/fused_ops.h) on one GPU in
# one call: the build against the wheel's libtorch, the kernels' tests, the block stack at batch 64
# with a Kineto profile of each setting (lf_bench_blocks --profile; scripts/trace_summary.py), and
# the sampler end to end with kernels auto and torch at batch 64 and 1 (lf_bench, fast mode, CUDA
# graph, unguided and both modules; the Pace edit's kernel, pace.kernels, on and off). Writes $OUT/kernels.tar.gz (JSON lines, summaries, traces).
# LF_KERNELS_FULL=1 also builds and runs the whole test suite (scripts/gpu_check.sh does it alone).
source "$(dirname "$0")/gpu_common.sh"
[ -e ../shared ] || ln -s "$LF_SHARED_DIR" ../shared
CARD="$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)"
echo "== card: $CARD; $(nproc) cores"
lf_gpu_configure -DLF_BUILD_TESTS=ON || exit 1
lf_gpu_build build.log lf_bench_blocks lf_model_unit_tests lf_pace_edit_tests lf_bench || exit 1
R="$OUT/kernels"; mkdir -p "$R/prof"
"$B/tests/model/lf_model_unit_tests" --gtest_filter='FusedAdaLN*:InferenceKernels*:FastLinear*:Denoiser*:Attention*:AdaLNProducts*' > "$R/unit.log" 2>&1
"$B/tests/guidance/lf_pace_edit_tests" >> "$R/unit.log" 2>&1
grep -E "^\[  (PASSED|FAILED|SKIPPED) |Failure|Expected|Which|error" "$R/unit.log" | head -40
PROFILE="${LF_KERNELS_PROFILE:-1}"  # 0: no block-stack profile, no batch-1 profile (a short call)
[ "$PROFILE" = 1 ] && echo "== block stack, batch 64 (CFG 128), fast"
[ "$PROFILE" = 1 ] && timeout 200 "$B/apps/bench/lf_bench_blocks" --batch 64 --iters 10 --precision fast --attention fused --profile "$R/prof" | tee "$R/blocks.jsonl"
[ "$PROFILE" = 1 ] && "$PY" scripts/trace_summary.py "$R"/prof/trace_pair_auto.json "$R"/prof/trace_pair_torch.json --top 22 | tee "$R/trace_summary.txt"
STATS="$LF_SHARED_DIR/data/stats/interhuman_262"
bench() {  # bench NAME FLAGS...
  echo "== $1"; local name=$1; shift
  timeout 150 "$B/apps/bench/lf_bench" --device cuda --label "$CARD" --mean "$STATS/global_mean.npy" --std "$STATS/global_std.npy" \
    --sample-steps 50 --precision fast --attention fused --cuda-graph 1 --deviation 1 --markdown "$R/$name.md" "$@" | tee -a "$R/bench.jsonl"
  [ -f "$R/$name.md" ] && cat "$R/$name.md"
}
# auto: lf's kernels in the denoiser (inference.kernels) and the Pace edit (pace.kernels); torch:
# LibTorch's ops in both; pace_torch: the denoiser's kernels, the Pace edit's LibTorch ops.
TORCH=(--kernels torch --guidance pace.kernels=torch)
bench b64_auto --batch 64 --samples 3 --iters 3 --variants unguided,both --kernels auto
bench b64_torch --batch 64 --samples 3 --iters 3 --variants unguided,both "${TORCH[@]}"
bench b1_auto --samples 10 --iters 10 --variants unguided,pace,adapter,both --kernels auto --breakdown 1
bench b1_pace_torch --samples 10 --iters 10 --variants unguided,both --kernels auto --guidance pace.kernels=torch --breakdown 1
bench b1_torch --samples 10 --iters 10 --variants unguided,both "${TORCH[@]}" --breakdown 1
# Where a guided batch-1 sample's extra time goes: one profiled sample of each variant.
mkdir -p "$R/prof1"
[ "$PROFILE" = 1 ] && bench b1_profile --samples 2 --iters 3 --variants unguided,both --profile "$R/prof1" > /dev/null
[ "$PROFILE" = 1 ] && "$PY" scripts/trace_summary.py "$R"/prof1/trace_unguided.json "$R"/prof1/trace_both.json --top 25 | tee "$R/trace_b1.txt"
rm -f "$R"/prof1/*.json  # large; the summary is kept
tar -C "$OUT" -czf "$OUT/kernels.tar.gz" kernels
