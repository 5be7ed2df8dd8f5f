#!/usr/bin/env bash
# Installs everything Handshape needs on a fresh Debian 12 machine, then
# configures and builds it. Idempotent: re-running only rebuilds what changed.
#   scripts/setup.sh [PRESET]      (default preset: release)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"

debian_packages=(
  build-essential cmake ninja-build pkg-config clang-format
  clang libclang-rt-14-dev          # the fuzz preset: clang and libFuzzer (scripts/fuzz.sh)
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libsqlite3-dev                    # the lexicon (studio)
  libpq-dev postgresql              # the team lexicon on PostgreSQL, and its tests' throw-away server
  libsodium-dev                     # the lexicon's accounts: Argon2id password hashes, session tokens
  libcpp-httplib-dev libssl-dev zlib1g-dev libbrotli-dev  # the studio's HTTP server
  emscripten node-acorn             # the studio's WebAssembly model
  libceres-dev                      # bounded least squares: the contact solver and the landmark fitter
  libpugixml-dev                    # SiGML (XML) input of `handshape from-notation`
  libtinygltf-dev libstb-dev        # glTF export (tinygltf, Debian build with the implementation)
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libmujoco-dev   # independent FK implementations for the cross-check
  libgl-dev                         # find_package(mujoco) requires OpenGL (FindOpenGL)
  # Hand mesh, offscreen rendering and charts (docs/rendering.md)
  libmeshoptimizer-dev                          # vertex-cache ordering of the hand mesh
  libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri   # EGL surfaceless + OpenGL (llvmpipe)
  libpng-dev                                    # PNG images
  libfreetype-dev fonts-dejavu-core             # chart labels
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev  # videos (render --sequence)
)

scripts/apt_install.sh setup "${debian_packages[@]}"

# The studio page's JavaScript (three.js, built into the binary) and the
# checks' Node packages, pinned by package-lock.json.
scripts/npm_ci.sh

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
