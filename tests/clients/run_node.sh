#!/bin/sh
# Runs one Node check after making sure the clients are installed.
#   run_node.sh NODE PROJECT_DIR SCRIPT ARGS...
set -eu
node=$1 root=$2
shift 2
for package in gltf-validator three; do
  if [ ! -d "$root/node_modules/$package" ]; then
    echo "node_modules/$package missing: run scripts/setup_clients.sh (npm ci)" >&2
    exit 1
  fi
done
exec "$node" "$@"
