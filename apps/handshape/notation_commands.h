#pragma once
// `handshape notate` and `handshape from-notation` (docs/notation.md,
// docs/cli.md): a pose in HamNoSys, SiGML and phonological features, and a
// HamNoSys or SiGML handshape back to a handshape/1 file.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace handshape::cli {

struct CliContext;

struct NotateSettings {
  std::string input = "-";           ///< a handshape/1 file, or - for standard input
  std::optional<std::string> shape;  ///< a library handshape by name instead
  bool all = false;                  ///< every library handshape
  bool text = false;                 ///< the short human form instead of JSON
  bool markdown = false;             ///< with --all: the docs table (docs/notation.md)
  bool compact = false;              ///< one-line JSON
  std::string update_file;           ///< with --markdown: rewrite this file's generated section
};
/// Exit 0, or 1 when the input cannot be read.
int runNotate(const NotateSettings& settings);

struct FromNotationSettings {
  std::string notation;      ///< HamNoSys Unicode, SiGML or symbol names
  std::string output = "-";  ///< handshape/1 file to write (atomically), - for standard output
  std::string name;          ///< the file's name field; default: the SiGML names
};
/// Exit 0 with a valid hand written, or 1 naming the bad symbol or the
/// validity rule the hand fails.
int runFromNotation(const FromNotationSettings& settings);

/// Registers notate and from-notation on the app (cli_context.h).
void registerNotationCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
