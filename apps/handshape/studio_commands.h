#pragma once
// `handshape studio`: the transcription studio (docs/studio.md).

#include <CLI/CLI.hpp>

#include <string>

namespace handshape::cli {

struct CliContext;

struct StudioCommandSettings {
  /// The lexicon: an SQLite file (created if missing) or a PostgreSQL database
  /// (a postgresql:// URI or a libpq connection string; lexiconBackendOf).
  std::string db = "handshape-lexicon.sqlite";
  /// PostgreSQL: the most connections this studio opens (its pool).
  int db_connections = 8;
  std::string host = "127.0.0.1";  ///< bind address (loopback only by default)
  int port = 8080;                 ///< 0 picks a free port
  bool seed = true;                ///< fill a new, empty lexicon with the library handshapes
  std::string web_root{};          ///< serve the page from this directory (development)
  /// The HamNoSysUnicode font for the notation panel; empty: Debian's path
  /// (StudioSettings::hamnosys_font).
  std::string hamnosys_font{};
  /// Require sign-in (docs/studio.md, "Accounts"); on anyway beyond loopback
  /// and on a PostgreSQL lexicon.
  bool accounts = false;
};
/// Serves until SIGINT or SIGTERM. Exit code 0 after a clean stop, 1 when the
/// lexicon cannot be opened or the port cannot be bound.
int runStudio(const StudioCommandSettings& settings);

/// Registers studio on the app (cli_context.h).
void registerStudioCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
