#include "pose_commands.h"

#include "cli_context.h"
#include "commands.h"
#include <memory>
#include <string>

namespace handshape::cli {
namespace {

// Beyond these no model is meant (HandModel::create refuses what it cannot
// build within them); CLI11's own PositiveNumber would print its bound,
// DBL_MIN, with 309 digits.
const CLI::Range kHandSizeRange(1.0, 10000.0);

// --hand-length / --hand-breadth on a command that builds a model.
void addHandSizeOptions(CLI::App* cmd, HandSizeSettings& size) {
  cmd->add_option("--hand-length", size.hand_length_mm,
                  "hand length in mm, wrist crease to middle fingertip (default 190)")
      ->check(kHandSizeRange);
  cmd->add_option("--hand-breadth", size.hand_breadth_mm,
                  "hand breadth in mm across the MCPs of index to pinky (default 84)")
      ->check(kHandSizeRange);
}

}  // namespace

void registerPoseCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    PoseSettings pose;
    std::string pose_hand;
    std::string pose_shape;  // the handshape library: pose --shape NAME
    ModelSettings model;
  };
  const auto st = std::make_shared<State>();
  CLI::App* pose_cmd = app.add_subcommand(
      "pose", "Pose a handshape file and print landmarks, joint angles and bodies as JSON");
  pose_cmd->add_option("file", st->pose.input, "handshape JSON file, or - for standard input")
      ->default_val("-");
  pose_cmd->add_option("--hand", st->pose_hand, "override the file's hand")
      ->check(CLI::IsMember({"left", "right"}));
  pose_cmd->add_flag("--compact", st->pose.output.compact, "print one-line JSON");
  addHandSizeOptions(pose_cmd, st->pose.size);
  pose_cmd->add_option("--shape", st->pose_shape,
                       "pose a library handshape by name instead of a file");
  pose_cmd->callback([&context, st] {
    context.command = [st] {
      PoseSettings& pose = st->pose;
      if (!st->pose_hand.empty()) pose.side = st->pose_hand == "left" ? Side::Left : Side::Right;
      if (!st->pose_shape.empty()) pose.shape = st->pose_shape;
      return runPose(pose);
    };
  });

  CLI::App* model_cmd =
      app.add_subcommand("model", "Print the model: geometry, rest frames, twists q_i, limits");
  model_cmd->add_flag("--compact", st->model.output.compact, "print one-line JSON");
  addHandSizeOptions(model_cmd, st->model.size);
  model_cmd->callback([&context, st] { context.command = [st] { return runModel(st->model); }; });
}

}  // namespace handshape::cli
