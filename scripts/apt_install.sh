#!/usr/bin/env bash
# Installs those of the given Debian packages that are not installed yet
# (apt-get, through sudo when not root). Idempotent; says what it installs.
# Used by setup.sh, setup_clients.sh and npm_ci.sh.
#   scripts/apt_install.sh CALLER PACKAGE...     (empty names are skipped)
set -euo pipefail
caller="$1"
shift
missing=()
for p in "$@"; do
  [ -n "$p" ] || continue
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -gt 0 ] || exit 0
echo "$caller: installing ${missing[*]}"
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
$sudo_cmd apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
