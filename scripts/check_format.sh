#!/usr/bin/env bash
# Fails when a tracked C++ file is not clang-formatted (.clang-format).
# Run by CTest (format.clang_format); fix with:
#   git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run -Werror
