#!/usr/bin/env bash
# scripts/gpu_check.sh — build and test lf against the libtorch inside the machine's PyTorch wheel
# (CUDA), then check CPU/CUDA agreement and run the speed sweep (scripts/gpu_bench.sh) on the GPU. Used on the GPU machine
# (docs/building.md); needs a folder with the shared goldens/data: LF_SHARED_DIR (default ../shared).
# LF_DEADLINE_EPOCH (seconds since the epoch) ends ctest in time for the checks after it;
# LF_CTEST_BUDGET_S gives its length instead; LF_GPU_BENCH=0 skips the speed sweep.
source "$(dirname "$0")/gpu_common.sh"
# The tests' configs name their assets as ../shared/...; on a machine that has only LF_SHARED_DIR
# (the device's .gpu_shared), link it there.
[ -e ../shared ] || ln -s "$LF_SHARED_DIR" ../shared
echo "== machine: $(nproc) cores; $("$LF_PYTHON" -c 'import torch;print("torch", torch.__version__, "cuda", torch.version.cuda, torch.cuda.get_device_name(0) if torch.cuda.is_available() else "no gpu")')"
lf_gpu_configure -DLF_BUILD_TESTS=ON || exit 1   # ON: a build tree configured by gpu_session.sh has it OFF in its cache
lf_gpu_build build.log || exit 1
T0=$SECONDS
# One intra-op thread per test: 16 tests in parallel with 16 threads each thrash the machine.
# LF_DEADLINE_EPOCH (date +%s): end ctest early enough to leave 45 s for the checks after it.
BUDGET="${LF_CTEST_BUDGET_S:-1200}"
if [ -n "${LF_DEADLINE_EPOCH:-}" ]; then BUDGET=$((LF_DEADLINE_EPOCH - $(date +%s) - 45)); [ "$BUDGET" -lt 20 ] && BUDGET=20; fi
echo "== ctest budget $BUDGET s"
OMP_NUM_THREADS="${LF_CTEST_THREADS:-1}" timeout "$BUDGET" ctest --test-dir "$B" -j"$(nproc)" --output-on-failure > "$OUT/ctest.log" 2>&1
echo "== ctest took $((SECONDS - T0)) s"
grep -E "tests passed|\(Failed\)|Not Run" "$OUT/ctest.log"
"$B/apps/lf/lf" verify-reference "$LF_SHARED_DIR/golden/intergen-tiny" | grep -E "FAIL|passed"
"$LF_PYTHON" scripts/convert_intergen.py "$LF_SHARED_DIR/golden/intergen-tiny/checkpoint.ckpt" "$B/tiny.pt" > /dev/null
for run in cpu:text cuda:text cpu:guided cuda:guided; do
  dev=${run%%:*}; traj=(); [ "${run#*:}" = guided ] && traj=(--trajectory configs/trajectories/circle_r1.csv)
  "$B/apps/lf/lf" generate --config configs/generate/tiny.yaml --checkpoint "$B/tiny.pt" --quiet "${traj[@]}" \
    --set assets.vocab="$LF_SHARED_DIR/data/clip/bpe_simple_vocab_16e6.txt.gz" \
    --set assets.mean="$LF_SHARED_DIR/data/stats/interhuman_262/global_mean.npy" \
    --set assets.std="$LF_SHARED_DIR/data/stats/interhuman_262/global_std.npy" --set device=$dev --out "$B/gen_${run/:/_}"
done
for kind in text guided; do
  "$LF_PYTHON" -c "import numpy as n,sys;a,b=[n.load(sys.argv[i]+'/motion.npy') for i in (2,3)];print('== cpu vs cuda',sys.argv[1],'generate (tiny, DDIM 50): max abs diff',abs(a-b).max(),'max |x|',abs(a).max())" $kind "$B/gen_cpu_$kind" "$B/gen_cuda_$kind"
done
for dev in cpu cuda; do echo "$dev guided: $(grep -o '"avg_err_m": [^,]*' "$B/gen_${dev}_guided/report.json" | head -1)"; done
[ "${LF_GPU_BENCH:-1}" = 1 ] || exit 0
# The speed sweep (every inference switch one at a time, guided variants, batch 1 and 64, the
# PyTorch reference on the same card): scripts/gpu_bench.sh, reusing this build.
LF_REBUILD=0 LF_GPU_BUILD="$B" OUT="$OUT" bash scripts/gpu_bench.sh
