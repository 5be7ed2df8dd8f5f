// `handshape`: the command-line tool. Every command is registered the same
// way, by its *_commands.h (cli_context.h); this file creates the app and
// the shared context, registers the commands in the order `--help` lists
// them, parses and runs the one that was parsed.

#include <CLI/CLI.hpp>

#include "cli_context.h"
#include "commands.h"
#include "export_commands.h"
#include "fit_commands.h"
#include "lexicon_commands.h"
#include "library_commands.h"
#include "notation_commands.h"
#include "pose_commands.h"
#include "render_commands.h"
#include "spell_commands.h"
#include "studio_commands.h"
#include <cerrno>
#include <cstring>
#include <iostream>

// Parses the flags and runs one command; main checks what it printed.
int run(int argc, char** argv) {
  using namespace handshape;
  CLI::App app{"Handshape: an articulated model of the human hand for sign language"};
  app.require_subcommand(1);
  cli::CliContext context;
  // CLI11 lists the commands (and their options) in registration order.
  cli::registerPoseCommands(app, context);      // pose, model
  cli::registerLibraryCommands(app, context);   // list, show, check, solve, report
  cli::registerNotationCommands(app, context);  // notate, from-notation
  cli::registerExportCommands(app, context);    // export
  cli::registerSpellCommands(app, context);     // spell
  cli::registerRenderCommands(app, context);    // render, chart
  cli::registerFitCommands(app, context);       // fit
  cli::registerStudioCommands(app, context);    // studio
  cli::registerLexiconCommands(app, context);   // lexicon copy, find, user ...
  CLI11_PARSE(app, argc, argv);
  return context.run();
}

int main(int argc, char** argv) {
  const int code = run(argc, argv);
  // Output is buffered: a full disk or a closed pipe on standard output is
  // only seen here, and must not end in exit 0.
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "Error writing <stdout>: " << std::strerror(errno) << '\n';
    return code == handshape::cli::kExitOk ? handshape::cli::kExitBadInput : code;
  }
  return code;
}
