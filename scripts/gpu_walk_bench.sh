#!/usr/bin/env bash
# scripts/gpu_walk_bench.sh — one GPU call: builds lf_bench against the wheel's libtorch and times a
# guided sample at batch 1 (fast mode, CUDA graphs) with the walking default (guidance.preset: walk)
# and with the paper's schedule, against the unguided one, for the full-size InterGen (random
# weights, T = 210) and the built-in model (T = 150, gentle/wide_s). Needs .gpu_stats/ holding
# InterGen's global_mean.npy / global_std.npy (copied from ../shared/data/stats/interhuman_262).
set -uo pipefail
export LF_SHARED_DIR=$PWD/.gpu_stats
source scripts/gpu_common.sh
nvidia-smi --query-gpu=name --format=csv,noheader
lf_gpu_configure -DLF_BUILD_TESTS=OFF || exit 1
lf_gpu_build build_bench.log lf_bench || exit 1
BB=$B/apps/bench/lf_bench
S=.gpu_stats
for g in walk paper; do
  echo "== full-size, batch 1, fast, graphed, preset $g"
  timeout 150 $BB --device cuda --mean $S/global_mean.npy --std $S/global_std.npy --sample-steps 50 --iters 10 --samples 10 --precision fast --attention fused --cuda-graph 1 --variants unguided,both --guidance preset=$g | tail -1
done
for g in walk paper; do
  echo "== built-in, batch 1, fast, graphed, preset $g"
  timeout 120 $BB --device cuda --model configs/model/builtin.yaml --checkpoint models/lf-mocap.pt --frames 150 --sample-steps 50 --iters 10 --samples 10 --precision fast --attention fused --cuda-graph 1 --variants unguided,both --trajectory configs/trajectories/walk/gentle/wide_s.csv --guidance preset=$g | tail -1
done
