#pragma once
// The commands of the `handshape` tool. Each command's registration
// (registerXCommands, cli_context.h) parses flags into these settings
// structs and calls one run function; each returns the exit code (0 ok,
// 1 bad input; CLI11 returns 2 for bad usage). pose and model are
// registered by pose_commands.h.

#include "handshape/model/digits.h"

#include <optional>
#include <string>

namespace handshape::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;

struct OutputSettings {
  bool compact = false;  ///< one-line JSON instead of indented
};

/// The hand's size; unset = the default hand (HL 190 mm, HB 84 mm).
struct HandSizeSettings {
  std::optional<double> hand_length_mm;
  std::optional<double> hand_breadth_mm;
};

struct PoseSettings {
  std::string input = "-";   ///< handshape file, or "-" for standard input
  std::optional<Side> side;  ///< overrides the file's "hand"
  HandSizeSettings size;
  std::optional<std::string> shape;  ///< pose a library handshape by name instead
  OutputSettings output;
};
int runPose(const PoseSettings& settings);

struct ModelSettings {
  HandSizeSettings size;
  OutputSettings output;
};
int runModel(const ModelSettings& settings);

}  // namespace handshape::cli
