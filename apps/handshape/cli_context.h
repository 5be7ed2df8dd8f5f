#pragma once
// What the commands of the `handshape` tool share, built once in one place
// (docs/architecture.md, "Apps"): the built-in library's name resolver and
// letter movements, the procedural hand mesh for glTF exports, and the
// command that was parsed. Every *_commands.h registers its commands with
//   void registerXCommands(CLI::App& app, CliContext& context);
// whose callbacks copy the hooks they need into the command's settings and
// set `command`; main.cpp only creates the app and the context, calls each
// register function, parses and returns run().

#include "handshape/core/result.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/mesh/hand_mesh.h"
#include "handshape/mesh/skinned_mesh.h"
#include "handshape/model/hand_model.h"

#include "commands.h"
#include "library_commands.h"
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace handshape::cli {

struct CliContext {
  /// Handshape names → handshapes: the built-in library (handshapeByName).
  HandshapeResolver resolver = [](std::string_view name) {
    return handshapeByName(std::string(name));
  };
  /// A letter's movement (J, Z: animation/letter_movements.h) by name.
  std::function<std::optional<HandshapeSequence>(std::string_view name)> movement =
      [](std::string_view name) { return movementByName(name); };
  /// The procedural hand surface (mesh/hand_mesh.h), built for a model: the
  /// mesh a glTF export skins.
  std::function<Result<SkinnedMesh>(const HandModel&)> mesh_builder =
      [](const HandModel& m) -> Result<SkinnedMesh> {
    Result<HandMesh> mesh = buildHandMesh(m);
    if (!mesh) return Error{mesh.error()};
    return std::move(mesh).value().skin;
  };
  /// Set by the parsed command's callback (after CLI11 has checked its
  /// flags); runs it and returns its exit code.
  std::function<int()> command;

  /// The exit code of the parsed command (kExitOk when none was set).
  int run() const { return command ? command() : kExitOk; }
};

}  // namespace handshape::cli
