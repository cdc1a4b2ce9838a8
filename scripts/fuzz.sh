#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS] — builds the libFuzzer targets (clang, ASan + UBSan) in build-fuzz/ and
# runs each for SECONDS (default 60) from a seed corpus of lf's own files and ../shared's. Inputs
# that crash or hang are saved under build-fuzz/findings/<target>/; each one found becomes a
# regression test in the parser's own test file (the first: tests/io/yaml_config_test.cpp). Needs clang and libclang-rt-14-dev (scripts/deps.sh fuzz).
set -uo pipefail
cd "$(dirname "$0")/.."
SECS="${1:-60}"
SHARED="${LF_SHARED_DIR:-$(cd ../shared 2>/dev/null && pwd)}"
B=build-fuzz
mkdir -p "$B"
echo "== lf fuzz: configuring and building the targets with clang (a few minutes on 2 cores)"
CC=clang CXX=clang++ cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLF_FUZZ=ON -DLF_BUILD_TESTS=OFF \
  -DLF_BUILD_APPS=OFF -DLF_WITH_OPENCV=OFF > "$B/configure.log" 2>&1 || { tail -20 "$B/configure.log"; exit 1; }
cmake --build "$B" -j"$(nproc)" --target lf_fuzz_npy lf_fuzz_bvh lf_fuzz_config lf_fuzz_trajectory lf_fuzz_tokenizer \
  > "$B/build.log" 2>&1 || { grep -E "error" -A3 "$B/build.log" | head -30; exit 1; }
C="$B/corpus"; rm -rf "$C"; mkdir -p "$C"/{npy,bvh,config,trajectory,tokenizer}
cp configs/generate/*.yaml configs/ablate/*.yaml "$C/config/" 2>/dev/null
printf '{"a": [1, 2.5e3, "x\\u00e9"], "b": {"c": null}}' > "$C/config/j.json"
for f in configs/trajectories/*.csv configs/trajectories/*.json; do
  case "$f" in *.csv) printf '\0' ;; *.json) printf '\1' ;; esac > "$C/trajectory/$(basename "$f")"; cat "$f" >> "$C/trajectory/$(basename "$f")"
done
printf 'Two people are dancing together.' > "$C/tokenizer/a.txt"
printf 'caf\xc3\xa9 \xff\xfe na\xcc\x88ive &amp; \xe2\x80\x9cquotes\xe2\x80\x9d' > "$C/tokenizer/b.txt"
if [ -n "$SHARED" ]; then
  for f in "$SHARED"/golden/intergen-tiny/den_t.npy "$SHARED"/golden/intergen-tiny/ddim_timestep_map.npy \
           "$SHARED"/golden/intergen-tiny/global_std.npy; do cp "$f" "$C/npy/" 2>/dev/null; done
  head -c 20000 "$(ls "$SHARED"/data/single_person/*/*.bvh | head -1)" > "$C/bvh/a.bvh" 2>/dev/null
  export LF_FUZZ_VOCAB="$SHARED/data/clip/bpe_simple_vocab_16e6.txt.gz"
fi
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1"  # libtorch's process-lifetime allocations are not leaks
status=0
for t in npy bvh config trajectory tokenizer; do
  [ "$t" = tokenizer ] && [ -z "${LF_FUZZ_VOCAB:-}" ] && { echo "== $t: skipped (no ../shared vocabulary)"; continue; }
  mkdir -p "$B/findings/$t"
  echo "== $t: fuzzing for $SECS s"
  "$B/fuzz/lf_fuzz_$t" -max_total_time="$SECS" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$B/findings/$t/" "$C/$t" > "$B/fuzz_$t.log" 2>&1
  rc=$?
  grep -E "^#[0-9]+ +DONE|^Done [0-9]+ runs" "$B/fuzz_$t.log" | tail -1
  if [ $rc -ne 0 ]; then status=1; echo "== $t: FINDING (exit $rc):"; grep -E "ERROR|SUMMARY|what\(\)|Test unit written" "$B/fuzz_$t.log" | head -8; fi
done
exit $status
