// `handshape`: the command-line tool. This file only parses flags into the
// settings of commands.h and calls one run function.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "library_commands.h"
#include "studio_commands.h"
#include <map>
#include <string>

namespace {
// --hand-length / --hand-breadth on a command that builds a model.
void addHandSizeOptions(CLI::App* cmd, handshape::cli::HandSizeSettings& size) {
  cmd->add_option("--hand-length", size.hand_length_mm,
                  "hand length in mm, wrist crease to middle fingertip (default 190)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hand-breadth", size.hand_breadth_mm,
                  "hand breadth in mm across the MCPs of index to pinky (default 84)")
      ->check(CLI::PositiveNumber);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace handshape;
  CLI::App app{"Handshape: an articulated model of the human hand for sign language"};
  app.require_subcommand(1);

  cli::PoseSettings pose;
  std::string pose_hand;
  CLI::App* pose_cmd = app.add_subcommand(
      "pose", "Pose a handshape file and print landmarks, joint angles and bodies as JSON");
  pose_cmd->add_option("file", pose.input, "handshape JSON file, or - for standard input")
      ->default_val("-");
  pose_cmd->add_option("--hand", pose_hand, "override the file's hand")
      ->check(CLI::IsMember({"left", "right"}));
  pose_cmd->add_flag("--compact", pose.output.compact, "print one-line JSON");
  addHandSizeOptions(pose_cmd, pose.size);
  std::string pose_shape;  // the handshape library: pose --shape NAME
  pose_cmd->add_option("--shape", pose_shape, "pose a library handshape by name instead of a file");

  cli::ModelSettings model;
  CLI::App* model_cmd =
      app.add_subcommand("model", "Print the model: geometry, rest frames, twists q_i, limits");
  model_cmd->add_flag("--compact", model.output.compact, "print one-line JSON");
  addHandSizeOptions(model_cmd, model.size);

  cli::LibraryCommands library_commands(app);  // list, show, check, solve, report

  // `handshape studio` (studio_commands.h).
  cli::StudioCommandSettings studio;
  CLI::App* studio_cmd = app.add_subcommand(
      "studio", "Serve the transcription studio: shape hands in the browser, save signs");
  studio_cmd->add_option("--db", studio.db, "lexicon file (SQLite; created if missing)")
      ->capture_default_str();
  studio_cmd->add_option("--port", studio.port, "port; 0 picks a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  studio_cmd->add_option("--host", studio.host, "address to bind (0.0.0.0: every interface)")
      ->capture_default_str();
  studio_cmd->add_flag("!--no-seed", studio.seed,
                       "do not fill a new lexicon with the library handshapes");
  studio_cmd->add_option("--web-root", studio.web_root,
                         "serve the page from this directory instead of the built-in files");

  CLI11_PARSE(app, argc, argv);

  if (const std::optional<int> code = library_commands.run()) return *code;
  if (*studio_cmd) return cli::runStudio(studio);

  if (*pose_cmd) {
    if (!pose_hand.empty()) pose.side = pose_hand == "left" ? Side::Left : Side::Right;
    if (!pose_shape.empty()) pose.shape = pose_shape;
    return cli::runPose(pose);
  }
  if (*model_cmd) return cli::runModel(model);
  return cli::kExitOk;
}
