#!/usr/bin/env bash
# scripts/gpu_train.sh — trains the built-in model on the GPU machine (docs/training.md "The built-in
# model"): builds lf against the PyTorch wheel's libtorch (CUDA) unless build-gpu/ has it, builds the
# training set from LF_SHARED_DIR's mocap (lf dataset), runs lf train with configs/train/builtin.yaml
# and copies the EMA weights, the log and the config to $OUT.
#   LF_SHARED_DIR    folder holding data/ (default ../shared)
#   LF_TRAIN_STEPS   steps (default: the config's); LF_TRAIN_SETS: more --set k=v, space separated
#   LF_BUILD_ALL=1   build every target (tests too), not only the lf program
#   LF_COPY_MODEL=0  do not copy the weights to $OUT
#   LF_TRAIN=0       stop after the training set is built
source "$(dirname "$0")/gpu_common.sh"
D="$LF_SHARED_DIR/data"
if [ ! -x "$B/apps/lf/lf" ] || [ "${LF_BUILD_ALL:-0}" = 1 ]; then
  lf_gpu_configure || exit 1
  target=(lf_cli); [ "${LF_BUILD_ALL:-0}" = 1 ] && target=()
  lf_gpu_build build.log "${target[@]}" || exit 1
fi
LF="$B/apps/lf/lf"
if [ ! -d data/lf-mocap ]; then
  T0=$SECONDS
  "$LF" dataset --config configs/data/lf_mocap.yaml --out data/lf-mocap --quiet \
    --set "bandai_namco.folders=[$D/single_person/bandai_namco/dataset-1,$D/single_person/bandai_namco/dataset-2]" \
    --set "sbu.archive=$D/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz" \
    --set "real_pairs.clips=[$D/two_person/cmu_18_01_19_01_walk_shake_hands/18_01.bvh+$D/two_person/cmu_18_01_19_01_walk_shake_hands/19_01.bvh]" \
    --set "reference_skeleton=$D/skeleton/t2m_tgt_offsets_000021.json" || exit 1
  echo "== dataset in $((SECONDS - T0)) s: $(head -c 300 data/lf-mocap/manifest.json | tr -d '\n' | grep -o '"counts".*' | head -c 200)"
fi
[ "${LF_TRAIN:-1}" = 0 ] && exit 0
sets=(); [ -n "${LF_TRAIN_STEPS:-}" ] && sets+=(--set "steps=$LF_TRAIN_STEPS")
for s in ${LF_TRAIN_SETS:-}; do sets+=(--set "$s"); done
T0=$SECONDS
"$LF" train --config configs/train/builtin.yaml --out out/train/builtin --quiet "${sets[@]}" || exit 1
echo "== train in $((SECONDS - T0)) s"
tail -3 out/train/builtin/train_log.csv
cp out/train/builtin/train_log.csv out/train/builtin/config.yaml "$OUT/"
# The device tool returns files of at most 16 MiB: the weights come back in two parts
# (cat final.ema.pt.part* > final.ema.pt).
[ "${LF_COPY_MODEL:-1}" = 1 ] && split -b 12M -d out/train/builtin/final.ema.pt "$OUT/final.ema.pt.part"
sha256sum out/train/builtin/final.ema.pt
