#!/usr/bin/env bash
# Installs everything Handshape needs on a fresh Debian 12 machine, then
# configures and builds it. Idempotent: re-running only rebuilds what changed.
#   scripts/setup.sh [PRESET]      (default preset: release)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"

debian_packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libsqlite3-dev                    # the lexicon (studio)
  libcpp-httplib-dev libssl-dev zlib1g-dev libbrotli-dev  # the studio's HTTP server
  emscripten node-acorn             # the studio's WebAssembly model
  chromium                          # the studio's browser tests (headless)
  libceres-dev                      # bounded least squares for the handshape contact solver
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libmujoco-dev   # independent FK implementations for the cross-check
  libgl-dev libopengl-dev            # find_package(mujoco) requires OpenGL (FindOpenGL)
)

missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The studio page's JavaScript dependencies (three.js; playwright-core for the
# browser tests), pinned by package-lock.json. Node itself may come from
# Debian or elsewhere; install Debian's if there is none.
if ! command -v npm >/dev/null; then
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi
if [ ! -d node_modules/three ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
