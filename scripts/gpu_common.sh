# scripts/gpu_common.sh — sourced by the GPU-machine scripts (gpu_check.sh, gpu_bench.sh,
# gpu_train.sh): the repository root as working directory, LF_SHARED_DIR, LF_PYTHON / PY, the
# build folder B (LF_GPU_BUILD, default build-gpu), OUT (default $B/out), and configure / build
# steps against the libtorch inside the machine's PyTorch wheel.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export LF_SHARED_DIR="${LF_SHARED_DIR:-$(cd ../shared && pwd)}"
export LF_PYTHON="${LF_PYTHON:-$(command -v python3)}"
PY="$LF_PYTHON"
B="${LF_GPU_BUILD:-build-gpu}"
OUT="${OUT:-$B/out}"; mkdir -p "$OUT"

# lf_gpu_configure [extra cmake -D...]: Release, the wheel's libtorch, warnings not fatal; prints the
# "-- lf:" lines (libtorch, fmt, CUDA graphs, ...). Unity batches of LF_GPU_UNITY_BATCH (default 4)
# sources: with Make, a target's sources start compiling only once the targets it links are built,
# so the module chain (core -> ... -> experiment) most likely runs one batch after another: batches of 16
# left most of the 16 cores idle (a fresh lf_cli build took 330-350 s); Ninja, where the machine has
# it (LF_GPU_NINJA=0: Make), compiles the modules' batches side by side: on the GPU machine (16 cores,
# Ninja in the PyTorch environment) a fresh lf_cli build takes about 130 s.
lf_gpu_configure() {
  local prefix gen=()
  prefix="$("$PY" -c 'import torch;print(torch.utils.cmake_prefix_path)')" || return 1
  [ -f "$B/CMakeCache.txt" ] || [ "${LF_GPU_NINJA:-1}" = 0 ] || ! command -v ninja > /dev/null || gen=(-G Ninja)
  cmake -S . -B "$B" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" -DLF_SHARED_DIR="$LF_SHARED_DIR" \
    -DLF_PYTHON="$PY" -DLF_WARNINGS_AS_ERRORS=OFF -DLF_UNITY_BATCH_SIZE="${LF_GPU_UNITY_BATCH:-4}" "$@" > "$OUT/configure.log" 2>&1 \
    || { tail -40 "$OUT/configure.log"; return 1; }
  grep -E "^-- lf:" "$OUT/configure.log"
}

# lf_gpu_build LOG [targets...]: all cores; no targets = everything. Prints the time and warning count.
lf_gpu_build() {
  local log="$OUT/$1" t0=$SECONDS; shift
  local targets=(); [ $# -gt 0 ] && targets=(--target "$@")
  cmake --build "$B" -j"$(nproc)" "${targets[@]}" > "$log" 2>&1 || { grep -E "error" -A3 "$log" | head -40; return 1; }
  echo "== built ${*:-everything} in $((SECONDS - t0)) s; compiler warnings: $(grep -c 'warning:' "$log")"
}
