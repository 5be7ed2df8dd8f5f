#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, address + undefined
# sanitizers) and runs each for SECONDS (default 30) from its committed seed
# corpus (fuzz/corpus/TARGET) with its dictionary (fuzz/dict). New inputs
# that add coverage are kept in build/fuzz/corpus/TARGET, never in the
# repository; a crash leaves its input in build/fuzz/crashes/ and exits
# non-zero. docs/fuzzing.md.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(handshape_json landmarks sequence bvh library lexicon_json lexicon_csv request_body notation pose_format holistic_json)
fi

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

dict_for() {
  case "$1" in
    bvh) echo fuzz/dict/bvh.dict ;;
    lexicon_csv) echo fuzz/dict/csv.dict ;;
    notation) echo fuzz/dict/notation.dict ;;
    pose_format) echo fuzz/dict/pose.dict ;;
    *) echo fuzz/dict/json.dict ;;
  esac
}

mkdir -p build/fuzz/crashes
for t in "${targets[@]}"; do
  corpus="build/fuzz/corpus/$t"
  mkdir -p "$corpus"
  echo "== fuzz: $t for ${seconds} s"
  # -max_len bounds one input (the readers' own limits are far above it);
  # -rss_limit_mb and -timeout turn a blow-up into a reported failure.
  "build/fuzz/fuzz/fuzz_$t" "$corpus" "fuzz/corpus/$t" \
    -dict="$(dict_for "$t")" -max_total_time="$seconds" -max_len=65536 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build/fuzz/crashes/$t-" 2>&1 | tail -n 12
done
