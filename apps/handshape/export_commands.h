#pragma once
// `handshape export`: a handshape or a sequence of handshapes to the formats
// animation tools read (docs/cli.md, "export"; docs/file_formats.md).

#include "handshape/core/result.h"
#include "handshape/formats/bvh.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/formats/landmarks.h"
#include "handshape/mesh/skinned_mesh.h"
#include "handshape/model/hand_model.h"

#include <CLI/CLI.hpp>

#include "commands.h"
#include <functional>
#include <optional>
#include <string>

namespace handshape::cli {

struct CliContext;

enum class ExportFormat { Glb, Gltf, Bvh, Landmarks };

struct ExportSettings {
  /// A handshape file, "-" for standard input, or a handshape NAME (resolved
  /// by `resolver` when no such file exists). Empty when `sequence` is set.
  std::string input;
  /// A handshape-sequence/1 file: export an animation instead of one pose.
  std::string sequence;
  std::string output;  ///< the file to write (atomically)
  /// Unset = from the output's extension (.glb, .gltf, .bvh, .json).
  std::optional<ExportFormat> format;
  std::optional<Side> side;  ///< overrides the file's or sequence's hand
  double fps = 30.0;         ///< animation samples per second (sequences); > 0
  bool mesh = true;          ///< glTF: include the skinned mesh (else the skeleton only)
  BvhSettings bvh;
  LandmarkShape landmarks_shape = LandmarkShape::MediaPipe;
  /// Handshape names → handshapes, for NAME inputs and named sequence keys.
  /// registerExportCommands connects the
  /// handshape library here (cli_context.h); unset, names are errors
  /// that say no library is connected. Sequence keys naming "*.json" are read
  /// as handshape files relative to the sequence file without it.
  HandshapeResolver resolver;
  /// A NAME whose letter is made by a movement (J, Z: animation/
  /// letter_movements.h) → its sequence, exported as an animation; nullopt
  /// for any other name. registerExportCommands connects the
  /// library's movements here.
  std::function<std::optional<HandshapeSequence>(std::string_view name)> movement;
  /// Builds the mesh the glTF skins (bound to the model's neutral pose, right
  /// hand). Unset = the stand-in boneBoxMesh; registerExportCommands
  /// connects the procedural hand mesh here (cli_context.h).
  std::function<Result<SkinnedMesh>(const HandModel&)> mesh_builder;
};
int runExport(const ExportSettings& settings);
/// What `export --sequence` does once the sequence is loaded: checks the
/// format and fps, overrides the hand if asked, samples and writes the file.
/// `handshape spell` writes its animations through this.
int exportSequence(const ExportSettings& settings, HandshapeSequence sequence);

/// "glb", "gltf", "bvh", "landmarks" (and the reverse, for flags).
std::optional<ExportFormat> exportFormatFromName(const std::string& text);

/// Registers export on the app (cli_context.h).
void registerExportCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
