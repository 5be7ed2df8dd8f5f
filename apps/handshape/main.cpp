// `handshape`: the command-line tool. This file only parses flags into the
// settings of commands.h and calls one run function.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "export_commands.h"
#include "fit_commands.h"
#include <map>
#include <string>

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

  cli::ModelSettings model;
  CLI::App* model_cmd =
      app.add_subcommand("model", "Print the model: geometry, rest frames, twists q_i, limits");
  model_cmd->add_flag("--compact", model.output.compact, "print one-line JSON");

  // export (export_commands.h): handshape or sequence -> glTF / GLB / BVH / landmarks.
  cli::ExportSettings exp;
  std::string exp_format, exp_hand, exp_bvh_units = "cm", exp_bvh_names = "model",
                                    exp_landmarks = "mediapipe";
  bool exp_no_mesh = false;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "Export a handshape (or a sequence) as glTF/GLB, BVH or landmark JSON");
  export_cmd->add_option("input", exp.input, "handshape file, - for standard input, or a name");
  export_cmd->add_option("--sequence", exp.sequence,
                         "handshape-sequence/1 file: export an animation");
  export_cmd->add_option("-o,--output", exp.output, "file to write")->required();
  export_cmd->add_option("--format", exp_format, "default: from the output's extension")
      ->check(CLI::IsMember({"glb", "gltf", "bvh", "landmarks"}));
  export_cmd->add_option("--hand", exp_hand, "override the hand")
      ->check(CLI::IsMember({"left", "right"}));
  export_cmd->add_option("--fps", exp.fps, "animation samples per second")->default_val(30.0);
  export_cmd->add_flag("--no-mesh", exp_no_mesh, "glTF: the skeleton only, no skinned mesh");
  export_cmd->add_option("--bvh-units", exp_bvh_units, "BVH lengths")
      ->check(CLI::IsMember({"cm", "mm", "m"}));
  export_cmd->add_option("--bvh-names", exp_bvh_names, "BVH joint names")
      ->check(CLI::IsMember({"model", "mixamo"}));
  export_cmd->add_option("--landmarks-shape", exp_landmarks, "landmark JSON shape")
      ->check(CLI::IsMember({"mediapipe", "arrays", "envelope"}));
  export_cmd->callback([&] {
    if (exp.input.empty() == exp.sequence.empty())
      throw CLI::ValidationError("export", "give either a handshape (FILE or NAME) or --sequence");
  });

  // fit (fit_commands.h): landmarks -> controls, pose and size per frame.
  cli::FitSettings fit;
  std::string fit_hand, fit_residual;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit", "Fit the controls, pose and size to hand landmarks (one frame or a sequence)");
  fit_cmd
      ->add_option("landmarks", fit.input,
                   "landmark JSON (MediaPipe, tfjs arrays, handshape-landmarks/1), or -")
      ->required();
  fit_cmd->add_option("-o,--output", fit.output, "write the fit here (default: standard output)");
  fit_cmd->add_option("--hand", fit_hand, "the hand the landmarks show (default: inferred)")
      ->check(CLI::IsMember({"left", "right"}));
  fit_cmd
      ->add_option("--residual", fit_residual,
                   "compare positions, or bones by direction (default: bones for MediaPipe)")
      ->check(CLI::IsMember({"positions", "bones"}));
  fit_cmd->add_option("--shapes", fit.shapes, "named handshapes to rank each frame against");
  fit_cmd->add_option("--nearest", fit.nearest_count, "candidates listed per frame")
      ->default_val(3)
      ->check(CLI::Range(1, 100));
  fit_cmd->add_flag("--compact", fit.output_format.compact, "write one-line JSON");

  CLI11_PARSE(app, argc, argv);

  if (*fit_cmd) {
    if (!fit_hand.empty()) fit.side = fit_hand == "left" ? Side::Left : Side::Right;
    if (!fit_residual.empty())
      fit.residual =
          fit_residual == "positions" ? FitResidual::Positions : FitResidual::BoneDirections;
    // fit.shapes: connect the handshape library's entries as the default here
    // when it merges.
    return cli::runFit(fit);
  }

  if (*pose_cmd) {
    if (!pose_hand.empty()) pose.side = pose_hand == "left" ? Side::Left : Side::Right;
    return cli::runPose(pose);
  }
  if (*model_cmd) return cli::runModel(model);
  if (*export_cmd) {
    exp.format = cli::exportFormatFromName(exp_format);
    if (!exp_hand.empty()) exp.side = exp_hand == "left" ? Side::Left : Side::Right;
    exp.mesh = !exp_no_mesh;
    exp.bvh.units_per_mm = exp_bvh_units == "mm" ? 1.0 : exp_bvh_units == "m" ? 1e-3 : 0.1;
    exp.bvh.naming = exp_bvh_names == "mixamo" ? BvhNaming::Mixamo : BvhNaming::Model;
    exp.landmarks_shape = exp_landmarks == "arrays"     ? LandmarkShape::Arrays
                          : exp_landmarks == "envelope" ? LandmarkShape::Envelope
                                                        : LandmarkShape::MediaPipe;
    // exp.resolver / exp.mesh_builder: connect the handshape library and the
    // procedural hand mesh here when they merge.
    return cli::runExport(exp);
  }
  return cli::kExitOk;
}
