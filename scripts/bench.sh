#!/usr/bin/env bash
# Builds the release preset and runs the kinematics benchmarks, then prints
# the ratios quoted in docs/performance.md. Packages come from scripts/setup.sh.
#   scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=Batch]
# The median of 5 repetitions is the figure to quote; run it on an idle
# machine (other processes on the same cores inflate every time).
set -euo pipefail
cd "$(dirname "$0")/.."

cmake --preset release >/dev/null
cmake --build --preset release --target kinematics_benchmark

echo "machine: $(lscpu | sed -n 's/^Model name:[[:space:]]*//p') ($(nproc) cores)"
results=build/release/bench/kinematics_benchmark.json
build/release/bench/kinematics_benchmark \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$results" --benchmark_out_format=json "$@"

if command -v python3 >/dev/null; then
  python3 - "$results" <<'EOF'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
median = {r["run_name"]: r["cpu_time"] for r in runs if r.get("aggregate_name") == "median"}
def ratio(slow, fast):
    if slow in median and fast in median:
        print(f"  {slow} / {fast}: {median[slow] / median[fast]:.1f}x")
print("ratios of median CPU times:")
for suffix in ("ControlsToLandmarks", "JointAnglesToLandmarks"):
    ours = "BM_Handshape_" + suffix.replace("Landmarks", "Pose")
    ratio("BM_Mujoco_" + suffix, ours)
    ratio("BM_Kdl_" + suffix, ours)
EOF
fi
