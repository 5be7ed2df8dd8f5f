#pragma once
// Registers `handshape pose` and `handshape model` (commands.h, docs/cli.md).

#include <CLI/CLI.hpp>

namespace handshape::cli {

struct CliContext;

/// Registers pose and model on the app (cli_context.h).
void registerPoseCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
