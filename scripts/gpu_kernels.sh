#!/usr/bin/env bash
# scripts/gpu_kernels.sh — lf's CUDA kernels (inference.kernels, lf/kernels/fused_ops.h; pace.kernels,
# lf/kernels/pace_ops.h; adapter.kernels, lf/kernels/adapter_ops.h) on one GPU in one call, within
# LF_KERNELS_BUDGET_S (default 480 s): the build against the wheel's libtorch, the kernels' tests
# (the model's, the Pace edit's, the adapter's), the
# sampler end to end (lf_bench, fast mode, CUDA graph) at batch 64 and 1 with every kernel on and
# every kernel off, and with the guidance's kernels off (pace.kernels, adapter.kernels); the block stack with and
# without the denoiser's kernels (lf_bench_blocks). LF_KERNELS_FULL=1 (the default where the shared
# folder is whole) builds everything and runs the whole test suite in the time left; LF_KERNELS_PROFILE=1 adds
# Kineto profiles of the block stack and of a batch-1 sample (scripts/trace_summary.py);
# LF_KERNELS_STAGES="b1_auto b64_auto" runs only the benches named (and "blocks", the block stack). Writes
# $OUT/kernels.tar.gz (JSON lines, Markdown tables, logs, summaries).
source "$(dirname "$0")/gpu_common.sh"
[ -e ../shared ] || ln -s "$LF_SHARED_DIR" ../shared
DEADLINE=$((SECONDS + ${LF_KERNELS_BUDGET_S:-480}))
left() { echo $((DEADLINE - SECONDS)); }
CARD="$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)"
echo "== card: $CARD; $(nproc) cores"
FULL="${LF_KERNELS_FULL:-auto}"  # auto: 1 where the shared folder is whole (the goldens' checkpoint there)
[ "$FULL" = auto ] && { [ -f "$LF_SHARED_DIR/golden/intergen-tiny/checkpoint.ckpt" ] && FULL=1 || FULL=0; }
PROFILE="${LF_KERNELS_PROFILE:-0}"
R="$B/kernels"; rm -rf "$R"; mkdir -p "$R/prof" "$R/prof1"  # outside $OUT: only the archive and the logs come back
pack() { cp "$OUT"/*.log "$R"/ 2>/dev/null; tar -C "$B" --exclude='kernels/prof1/*.json' -czf "$OUT/kernels.tar.gz" kernels; }
trap pack EXIT
lf_gpu_configure -DLF_BUILD_TESTS=ON || exit 1
if [ "$FULL" = 1 ]; then lf_gpu_build build.log || exit 1
else lf_gpu_build build.log lf_bench_blocks lf_model_unit_tests lf_pace_edit_tests lf_adapter_tests lf_bench || exit 1; fi
"$B/tests/model/lf_model_unit_tests" --gtest_filter='FusedAdaLN*:InferenceKernels*:FastLinear*:Denoiser*:Attention*:AdaLNProducts*' > "$R/unit.log" 2>&1
"$B/tests/guidance/lf_pace_edit_tests" >> "$R/unit.log" 2>&1
"$B/tests/guidance/lf_adapter_tests" >> "$R/unit.log" 2>&1
grep -E "^\[adapter kernels\]" "$R/unit.log"
grep -E "^\[  (PASSED|FAILED|SKIPPED) |Failure|Expected|Which|error" "$R/unit.log" | head -40
pack
STATS="$LF_SHARED_DIR/data/stats/interhuman_262"
STAGES=" ${LF_KERNELS_STAGES:-all} "  # e.g. "b1_auto b64_auto": only these benches (and "blocks"); all: every one
want() { [ "$STAGES" = " all " ] || [[ "$STAGES" == *" $1 "* ]]; }
bench() {  # bench NAME FLAGS...
  want "$1" || return 0
  echo "== $1 ($(left) s left)"; local name=$1; shift
  timeout 150 "$B/apps/bench/lf_bench" --device cuda --label "$CARD" --mean "$STATS/global_mean.npy" --std "$STATS/global_std.npy" \
    --sample-steps 50 --precision fast --attention fused --cuda-graph 1 --deviation 1 --markdown "$R/$name.md" "$@" | tee -a "$R/bench.jsonl"
  [ -f "$R/$name.md" ] && cat "$R/$name.md"
  pack  # after each stage: a call cut off at its limit still returns what ran
}
# auto: every default, lf's kernels in the denoiser (inference.kernels), in the Pace edit
# (pace.kernels) and in the adapter's loop (adapter.kernels); guidance_torch: the denoiser's kernels,
# the guidance on LibTorch's (graphed) ops; torch: LibTorch's ops everywhere.
GTORCH=(--guidance pace.kernels=torch --guidance adapter.kernels=torch)
TORCH=(--kernels torch "${GTORCH[@]}")
# The targets first (a call cut off at its limit keeps them), then the comparisons.
bench b1_auto --samples 10 --iters 10 --variants unguided,pace,adapter,both --kernels auto --breakdown 1
bench b64_auto --batch 64 --samples 3 --iters 3 --variants unguided,both --kernels auto
bench b1_guidance_torch --samples 10 --iters 10 --variants unguided,pace,adapter,both --kernels auto "${GTORCH[@]}" --breakdown 1
bench b64_guidance_torch --batch 64 --samples 3 --iters 3 --variants both --kernels auto "${GTORCH[@]}"
bench b1_torch --samples 10 --iters 10 --variants unguided,both "${TORCH[@]}" --breakdown 1
bench b64_torch --batch 64 --samples 3 --iters 3 --variants unguided,both "${TORCH[@]}"
PROF=(); [ "$PROFILE" = 1 ] && PROF=(--profile "$R/prof")
if want blocks; then
  echo "== block stack, batch 64 (CFG 128), fast ($(left) s left)"
  timeout 120 "$B/apps/bench/lf_bench_blocks" --batch 64 --iters 10 --precision fast --attention fused "${PROF[@]}" | tee "$R/blocks.jsonl"
fi
if [ "$PROFILE" = 1 ]; then
  "$PY" scripts/trace_summary.py "$R"/prof/trace_pair_auto.json "$R"/prof/trace_pair_torch.json --top 22 | tee "$R/trace_summary.txt"
  bench b1_profile --samples 2 --iters 3 --variants unguided,both --profile "$R/prof1" > /dev/null
  "$PY" scripts/trace_summary.py "$R"/prof1/trace_unguided.json "$R"/prof1/trace_both.json --top 25 | tee "$R/trace_b1.txt"
fi
if [ "$FULL" = 1 ]; then
  BUDGET=$(( $(left) - 15 ))
  if [ "$BUDGET" -ge 60 ]; then
    echo "== the whole suite, ctest budget $BUDGET s"
    OMP_NUM_THREADS=1 timeout "$BUDGET" ctest --test-dir "$B" -j"$(nproc)" --output-on-failure > "$R/ctest.log" 2>&1
    grep -E "tests passed|\(Failed\)|Not Run|\(Timeout\)" "$R/ctest.log"
  else
    echo "== the whole suite: not run, $BUDGET s left"
  fi
fi
