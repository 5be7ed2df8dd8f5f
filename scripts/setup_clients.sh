#!/usr/bin/env bash
# Installs the real clients that check the exported files (tests/clients/):
# the Node packages pinned in package-lock.json (Khronos glTF-Validator,
# three.js, MediaPipe Hands, playwright-core) with `npm ci`, Debian's Chromium
# (driven by playwright-core for the MediaPipe check and the studio's browser
# tests) and Debian's Blender with numpy (its glTF importer needs numpy;
# --no-install-recommends leaves it out). Idempotent.
#   scripts/setup_clients.sh            (HANDSHAPE_SKIP_BLENDER=1 skips Blender)
set -euo pipefail
cd "$(dirname "$0")/.."

debian_packages=(python3-numpy blender chromium)
[ "${HANDSHAPE_SKIP_BLENDER:-0}" = 1 ] && debian_packages=("${debian_packages[@]/blender/}")

scripts/apt_install.sh setup_clients "${debian_packages[@]}"

scripts/npm_ci.sh
