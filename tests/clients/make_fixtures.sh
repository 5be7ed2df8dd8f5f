#!/bin/sh
# Writes the files the real-client checks read into OUTDIR: the fixture
# writer's exports with their expected.json, plus the same kinds of files made
# by the `handshape export` command a user runs.
#   make_fixtures.sh EXPORT_FIXTURES HANDSHAPE_CLI SAMPLES_DIR OUTDIR
set -eu
fixtures=$1 cli=$2 samples=$3 out=$4
rm -rf "$out"
"$fixtures" "$out"
"$cli" export "$samples/letter_d.json" -o "$out/cli_letter_d.glb"
"$cli" export "$samples/letter_d.json" --hand left -o "$out/cli_letter_d_left.gltf"
"$cli" export --sequence "$samples/sequence_d_fist_d.json" -o "$out/cli_sequence.glb"
"$cli" export --sequence "$samples/sequence_d_fist_d.json" --fps 60 --no-mesh -o "$out/cli_sequence_skeleton.gltf"
"$cli" export --sequence "$samples/sequence_d_fist_d.json" -o "$out/cli_sequence.bvh"
"$cli" export z -o "$out/cli_letter_z.glb"
