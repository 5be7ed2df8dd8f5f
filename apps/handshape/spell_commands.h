#pragma once
// `handshape spell TEXT` (docs/cli.md, "spell"; docs/animation.md): text to
// a fingerspelled animation, written as a handshape-sequence/1 or through
// `export`'s writers (GLB, glTF, BVH, landmarks).

#include "handshape/animation/fingerspelling.h"

#include <CLI/CLI.hpp>

#include "export_commands.h"
#include <optional>
#include <string>

namespace handshape::cli {

struct CliContext;

/// What `spell` writes: the sequence file itself, or an export.
enum class SpellOutput { Sequence, Export };

struct SpellCommandSettings {
  std::string text;  ///< the letters and digits to spell
  SpellSettings spell;
  /// The output (exp.output), frame rate (exp.fps, default 60 for spelling),
  /// hand-mesh builder and BVH and landmark options, as `export` takes them.
  /// exp.format unset and `sequence` unset: from the extension, where
  /// ".json" is the sequence and ".landmarks.json" the landmarks.
  ExportSettings exp;
  std::optional<SpellOutput> output;  ///< --format sequence forces the sequence file
  /// Print the letter-pair report (docs/animation.md, "Measurements") as a
  /// Markdown table at exp.fps instead of spelling; to exp.output if set.
  bool report = false;
};
int runSpell(const SpellCommandSettings& settings);

/// Registers spell on the app (cli_context.h).
void registerSpellCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
