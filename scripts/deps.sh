#!/usr/bin/env bash
# scripts/deps.sh — installs the Debian 12 packages lf needs, only those that are missing.
# Sourced by scripts/test.sh and scripts/demo.sh; safe to run again (it does nothing when all
# packages are present). Needs root (or sudo) only when something must be installed.
LF_DEBIAN_PACKAGES=(
  cmake g++ make
  libtorch-dev libopenblas0-pthread   # LibTorch 1.13 (CPU); OpenBLAS: without it matmuls are ~20x slower
  libeigen3-dev libyaml-cpp-dev libfmt-dev libgtest-dev zlib1g-dev libutf8proc-dev
  libgloo-dev                         # Gloo's headers, which c10d's ProcessGroupGloo.hpp includes (docs/distributed.md)
  libopencv-dev                       # optional at build time (rendering); installed for the demo
  python3 python3-torch python3-numpy # checkpoint conversion scripts only
)

lf_install_deps() {
  local missing=()
  for p in "${LF_DEBIAN_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "lf: installing missing Debian packages: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

# lf_build [build-dir] [target...]: configure (once) and build (everything by default),
# reusing an existing build.
lf_build() {
  local dir="${1:-build}"
  shift || true
  local jobs targets=()
  jobs="$(nproc 2>/dev/null || echo 2)"
  for t in "$@"; do targets+=(--target "$t"); done
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DLF_WARNINGS_AS_ERRORS=ON >/dev/null
  cmake --build "$dir" -j"$jobs" "${targets[@]}"
}

# lf_python: prints a python3 that can import torch ($LF_PYTHON, python3 on PATH, /usr/bin/python3).
lf_python() {
  local c
  for c in "${LF_PYTHON:-}" python3 /usr/bin/python3; do
    [ -n "$c" ] && "$c" -c "import torch" >/dev/null 2>&1 && { echo "$c"; return 0; }
  done
  echo "lf: no python3 with torch found (install python3-torch or set LF_PYTHON)" >&2
  return 1
}
