#!/usr/bin/env bash
# The main job: set up, build, and start the transcription studio on a lexicon
# seeded with the library handshapes; it prints the address to open (Ctrl-C
# stops it). `scripts/run.sh pose` poses the sample handshape instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
if [ "${1:-}" = "pose" ]; then
  exec build/release/apps/handshape/handshape pose samples/letter_d.json
fi
exec build/release/apps/handshape/handshape studio --db "${HANDSHAPE_LEXICON:-handshape-lexicon.sqlite}"
