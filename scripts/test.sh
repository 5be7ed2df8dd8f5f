#!/usr/bin/env bash
# Set up, build and run every test: the release build (GCC, warnings as errors),
# then the address+undefined sanitizer build (clang, warnings as errors: the
# second compiler; docs/architecture.md), then each libFuzzer target for
# FUZZ_SECONDS (default 30; docs/fuzzing.md). Benchmarks are built, not timed here.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup_clients.sh  # real clients for the export checks (tests/clients/)
for preset in release asan; do
  echo "== test: preset $preset"
  scripts/setup.sh "$preset"
  ctest --preset "$preset"
done
echo "== test: fuzz"
scripts/fuzz.sh "${FUZZ_SECONDS:-30}"
