#!/usr/bin/env bash
# Installs the Node packages pinned in package-lock.json (three.js for the
# studio page; the checks' clients) with `npm ci`, only when the lock file
# changed since the last install: its hash is kept in node_modules (mtimes are
# unreliable across checkouts). Installs Debian's nodejs and npm if there is
# no npm. Called by setup.sh and setup_clients.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

command -v npm >/dev/null 2>&1 || scripts/apt_install.sh npm_ci nodejs npm
lock_hash="$(sha256sum package-lock.json | cut -d' ' -f1)"
if [ "$(cat node_modules/.handshape-lock-sha256 2>/dev/null)" != "$lock_hash" ]; then
  echo "npm_ci: npm ci"
  npm ci --no-audit --no-fund --loglevel=error
  echo "$lock_hash" > node_modules/.handshape-lock-sha256
fi
