#!/usr/bin/env bash
# tests/support/check_link_order.sh EXE... — fails unless each executable lists libstdc++ before any
# LibTorch library (libtorch*, libc10*) in its DT_NEEDED entries. PyTorch 2.x wheels export a
# static copy of libstdc++ code (std::filesystem; pytorch/pytorch#133437); with libtorch first,
# calls such as fs::remove_all bind to that copy and crash (third_party/dependencies.cmake).
set -euo pipefail
command -v readelf >/dev/null || { echo "check_link_order: readelf not found (install binutils)"; exit 1; }
for exe in "$@"; do
  mapfile -t needed < <(readelf -d "$exe" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  std=-1; torch=-1
  for i in "${!needed[@]}"; do
    case "${needed[$i]}" in
      libstdc++.so*) [ "$std" -lt 0 ] && std=$i ;;
      libtorch*|libc10*) [ "$torch" -lt 0 ] && torch=$i ;;
    esac
  done
  if [ "$std" -lt 0 ] || [ "$torch" -lt 0 ] || [ "$std" -gt "$torch" ]; then
    echo "check_link_order: $exe: libstdc++ must come before LibTorch in DT_NEEDED, got: ${needed[*]}"
    exit 1
  fi
  echo "check_link_order: $exe: ok (libstdc++ #$std, first LibTorch library #$torch)"
done
