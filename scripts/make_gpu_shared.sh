#!/usr/bin/env bash
# scripts/make_gpu_shared.sh — fills .gpu_shared (git-ignored) with the parts of ../shared that a
# device call reads, within the 64 MiB that a call carries together with the working tree:
#   bash scripts/make_gpu_shared.sh train   data/ for scripts/gpu_train.sh / gpu_session.sh (about 24 MiB)
#   bash scripts/make_gpu_shared.sh full    + golden/, the CLIP vocabulary, the interaction plans and the
#                                           other clips the tests read: scripts/gpu_check.sh (about 50 MiB)
# then call the device with carry [".gpu_shared"] and LF_SHARED_DIR=$PWD/.gpu_shared.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC="${LF_SHARED_DIR:-../shared}"
KIND="${1:-train}"
DST=.gpu_shared
LIMIT_MIB=62   # the call's 64 MiB, less a margin
parts=(data/README.md data/stats data/skeleton data/two_person data/single_person/bandai_namco)
case "$KIND" in
  train) ;;
  full) parts+=(golden data/clip data/interaction_plans data/single_person/aistpp_smpl
                data/single_person/cmu_131_bvh11 reference/intergen-spec.md) ;;
  *) echo "make_gpu_shared.sh: got '$KIND', expected train or full" >&2; exit 2 ;;
esac
rm -rf "$DST.tmp"
for p in "${parts[@]}"; do
  [ -e "$SRC/$p" ] || { echo "make_gpu_shared.sh: $SRC/$p is missing" >&2; exit 1; }
  mkdir -p "$DST.tmp/$(dirname "$p")"
  cp -r "$SRC/$p" "$DST.tmp/$p"
done
tree_kib=$(git ls-files -z | xargs -0 du -k -c 2>/dev/null | tail -1 | cut -f1)
shared_kib=$(du -sk "$DST.tmp" | cut -f1)
total_mib=$(( (tree_kib + shared_kib) / 1024 ))
if [ "$total_mib" -gt "$LIMIT_MIB" ]; then
  rm -rf "$DST.tmp"
  echo "make_gpu_shared.sh: $KIND needs ${total_mib} MiB with the working tree, more than ${LIMIT_MIB}" >&2; exit 1
fi
rm -rf "$DST" && mv "$DST.tmp" "$DST"
echo "$DST ($KIND): $((shared_kib / 1024)) MiB, ${total_mib} MiB with the tracked tree"
